// The planner's presets (docs/CONVENTIONS.md, Scenario and robot files: presets): what a
// scenario's `planner:` map starts from before its keys are read. `arm`, the default, reaches a
// reachable static target on an arm of any size without a tuned key; `paper` is Table I's
// simulation column and the paper's mode exactly (PlannerParams{}).
#pragma once

#include <string>

#include "core/model/robot_model.h"
#include "core/planner/planner_params.h"

namespace tendril {

enum class PlannerPreset { kArm, kPaper };
const char* PlannerPresetName(PlannerPreset preset);
// "arm" | "paper"; false if unknown.
bool ParsePlannerPreset(const std::string& name, PlannerPreset* preset);

// Table I's limit-field gain sigma and the zeta L it was chosen for (L = 0.12 m, zeta = 0.3):
// the arm preset scales sigma by (zeta L)^2 so the field's gain 2 sigma / (zeta L)^2 (eq. 11)
// is the paper's on the arm's stiffest segment.
inline constexpr double kPaperSigma = 0.04167;
inline constexpr double kPaperStrainSpan = 0.3 * 0.12;  // zeta L [m]

// The parameters of `preset` for `robot`:
// - paper: PlannerParams{}.
// - arm: Table I's gains with sigma scaled to the arm (above), mu = 0.25 1/m (the limit field's
//   weight w(x) of eq. 13 fades near the target instead of holding the tip off it), the limit
//   field in the null space of the tip task below 0.8 of every strain limit, and the whole-body
//   mode (surface distances, closest-point PSPs, slowdown, escape by circulation).
PlannerParams PresetParams(PlannerPreset preset, const RobotModel& robot);

// The settings `guide: global` needs (docs/CONVENTIONS.md, Global guide: companion settings):
// the limit field in the null space below 0.8 and escape none (a stall replans instead of
// circulating). Applied to every one the file did not set.
struct GuideCompanions {
  bool limit_nullspace_below_set = false;
  bool escape_set = false;
};
// Sets the companions the file left unset; returns "" or, when the file set one to a value the
// guide cannot work with, the message naming the conflicting keys.
std::string ApplyGuideCompanions(const GuideCompanions& set_by_file, PlannerParams* params);

}  // namespace tendril
