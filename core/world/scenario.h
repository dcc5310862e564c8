// A scenario file (docs/CONVENTIONS.md, Scenario and robot files): robot, planner parameters,
// simulation settings, initial state, target and obstacles. Loading validates everything and
// reports "file:line: what is wrong".
#pragma once

#include <string>
#include <vector>

#include "core/model/robot_model.h"
#include "core/planner/planner.h"
#include "core/planner/planner_params.h"
#include "core/world/actuator_script.h"
#include "core/world/obstacle.h"

namespace tendril {

struct TargetSpec {
  bool at_tip = false;           // start at the initial tip position
  Vec3 position = Vec3::Zero();  // start position (resolved when at_tip) [m]
  Vec3 velocity = Vec3::Zero();  // constant velocity [m/s]
  bool has_end = false;          // with `line_to`: move toward `end` at `speed`, then stop
  Vec3 end = Vec3::Zero();
  double speed = 0;
  double start_time = 0;  // the target starts moving at this time [s]
  Vec3 At(double t) const;
  // The same motion with time t as its origin: At'(s) == At(t + s) [s].
  TargetSpec Rebased(double t) const;
};

// What the planner plans on (docs/USER_GUIDE.md, Homing and the backbone observer): the encoders'
// state through the constant-curvature model, or the backbone observer's estimate.
enum class EstimateMode { kModel, kObserver };
const char* EstimateModeName(EstimateMode mode);
// "model" or "observer"; false for anything else.
bool ParseEstimateMode(const std::string& name, EstimateMode* mode);

struct SimSettings {
  double dt = 0.001;            // planner and plant period [s]
  double duration = 20.0;       // [s]
  unsigned long long seed = 1;  // noise seed
  double tracker_noise = 0;     // standard deviation of the measured tip per axis [m]
  EstimateMode estimate = EstimateMode::kModel;
  double reach_tolerance = 0.005;  // a static target is reached within this final tip error [m]
};

struct Scenario {
  std::string name;
  std::string file;        // where it was loaded from ("" if built in code or from text)
  std::string robot_name;  // as written in the file
  RobotModel robot;
  PlannerParams planner;
  SimSettings sim;
  VecQ initial_q;
  TargetSpec target;
  std::vector<WorldObstacle> obstacles;  // as of t = 0 (`time` 0), as the file says
  // Motor pulls that the run follows instead of the planner's fields (docs/CALIBRATION.md, An
  // excitation plan); empty in every other scenario.
  ActuatorScript script;
};

// How a scenario's text is read and written (docs/CONVENTIONS.md, Scenario and robot files): a
// file's planner map starts from its `preset` (arm when none is named) and gets the global
// guide's companion settings; a recording's (its header, scenario and parameter records) is
// exact over Table I (the paper preset), as the paper's recordings always held it.
enum class ScenarioText { kFile, kRecorded };

// name: config/scenarios/<name>.yaml; anything with '/' or ending in .yaml is a path.
std::string ScenarioPath(const std::string& name_or_path);
// Throws ConfigError "file:line: what is wrong".
Scenario LoadScenario(const std::string& name_or_path);
// The same from the text of a scenario file (e.g. one carried by a recording). `origin` names
// the text in errors ("origin:line: what is wrong"); a relative robot path is looked up as for
// a file at `origin`, then as given. The result's `file` is "".
Scenario LoadScenarioFromYaml(const std::string& text, const std::string& origin,
                              ScenarioText reading = ScenarioText::kFile);
// The planner parameters as a YAML flow map (a scenario's `planner:` value), and back (read as
// a recording's, over Table I); the reader throws ConfigError "origin:line: ..." like
// LoadScenario.
std::string PlannerParamsToYaml(const PlannerParams& params,
                                ScenarioText text = ScenarioText::kRecorded);
PlannerParams PlannerParamsFromYaml(const std::string& text, const std::string& origin);

// Writes a scenario file that LoadScenario reads back to the same scenario (kFile), or the text
// a recording carries, read back with ScenarioText::kRecorded (kRecorded).
std::string ScenarioToYaml(const Scenario& scenario, ScenarioText text = ScenarioText::kFile);
// Names of the scenarios shipped in config/scenarios.
std::vector<std::string> ListScenarios();

}  // namespace tendril
