// A scenario's actuator script (docs/CALIBRATION.md, An excitation plan): motor pulls given per
// period, which the run follows in actuator space instead of the planner's fields, e.g. to move
// each tendon alone for calibration data. Parsed and checked with the scenario; the 1 kHz cycle
// only interpolates between the lengths computed here (no allocation).
#pragma once

#include <string>
#include <vector>

#include "core/base/types.h"
#include "core/base/yaml_reader.h"
#include "core/model/robot_model.h"

namespace tendril {

struct ActuatorScript {
  double period = 0;                // time between rows [s]; 0: no script
  std::vector<VecQ> pulls;          // per row the motors' pulls [m] (tendon order, + shortens)
  std::vector<std::string> labels;  // per row the pattern it belongs to ("" when unnamed)
  std::vector<VecQ> q;              // per row the planner's q (base at the initial state's)

  bool empty() const { return pulls.empty(); }
  double duration() const { return empty() ? 0 : period * static_cast<double>(pulls.size() - 1); }
  // The script's lengths at time t [s], linear between rows, held at the ends; into *q (sized
  // as the rows). No allocation.
  void At(double t, VecQ* q) const;
  // The pattern label of the row in effect at t ("" when none).
  const std::string& LabelAt(double t) const;
};

// Reads `script: {period: P, pulls: [[mm, ...], ...], labels: [[row, name], ...]}`; every row
// has the robot's 3N pulls [mm], finite, within +-50 mm, and its lengths (through the robot's
// routing, tight tendons) within the strain limits. Throws ConfigError "file:line: ..." naming
// the row and tendon.
ActuatorScript ParseActuatorScript(const YamlReader& r, const YAML::Node& node,
                                   const RobotModel& robot, const VecQ& initial_q);
// The `script:` block as ParseActuatorScript reads it back (pulls in mm, 6 decimals).
std::string ActuatorScriptToYaml(const ActuatorScript& script);

// The actuator velocity that follows `script` at time t from measured lengths q: the script's
// own rate plus a correction of the error over 0.1 s, each entry within +-speed_cap [m/s]; base
// entries zero. No allocation once `ref`, `ref_next` and `qdot` have their size.
void FollowScript(const ActuatorScript& script, double t, double dt, const VecQ& q,
                  double speed_cap, VecQ* ref, VecQ* ref_next, VecQ* qdot);

}  // namespace tendril
