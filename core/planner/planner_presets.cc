#include "core/planner/planner_presets.h"

#include <algorithm>

namespace tendril {

const char* PlannerPresetName(PlannerPreset preset) {
  return preset == PlannerPreset::kPaper ? "paper" : "arm";
}

bool ParsePlannerPreset(const std::string& name, PlannerPreset* preset) {
  for (PlannerPreset p : {PlannerPreset::kArm, PlannerPreset::kPaper}) {
    if (name == PlannerPresetName(p)) {
      *preset = p;
      return true;
    }
  }
  return false;
}

PlannerParams PresetParams(PlannerPreset preset, const RobotModel& robot) {
  PlannerParams p;
  if (preset == PlannerPreset::kPaper) return p;
  double span = kPaperStrainSpan;
  if (!robot.segments.empty()) {
    span = robot.segments[0].max_strain * robot.segments[0].normal_length;
    for (const SegmentSpec& s : robot.segments)
      span = std::min(span, s.max_strain * s.normal_length);
  }
  p.sigma = kPaperSigma * (span / kPaperStrainSpan) * (span / kPaperStrainSpan);
  p.mu = 0.25;
  p.limit_nullspace_below = 0.8;
  SetWholeBodyMode(&p);
  return p;
}

std::string ApplyGuideCompanions(const GuideCompanions& set, PlannerParams* p) {
  if (p->guide != GuideMode::kGlobal) return "";
  if (!set.limit_nullspace_below_set) p->limit_nullspace_below = 0.8;
  if (!set.escape_set) p->escape = EscapeMode::kNone;
  if (p->escape == EscapeMode::kCirculate) {
    return "'guide: global' and 'escape: circulate' conflict: with the guide a stall replans "
           "instead of circulating; leave 'escape' out or set 'escape: none'";
  }
  return "";
}

}  // namespace tendril
