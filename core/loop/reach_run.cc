#include "core/loop/reach_run.h"

#include <stdexcept>

#include "core/loop/simulation.h"

namespace tendril {

const char* ReachModeName(ReachMode m) {
  switch (m) {
    case ReachMode::kPaper:
      return "pf-paper";
    case ReachMode::kWholeBody:
      return "pf-wholebody";
    case ReachMode::kHardLimit:
      return "hardlimit";
    case ReachMode::kNullSpace:
      return "nullspace";
    case ReachMode::kGuided:
      return "guided-wholebody";
    case ReachMode::kWholeBodyNullLimit:
      return "pf-wholebody-nslimit";
  }
  return "?";
}

const std::vector<ReachMode>& AllReachModes() {
  static const std::vector<ReachMode> modes = {
      ReachMode::kPaper,     ReachMode::kWholeBody, ReachMode::kHardLimit,
      ReachMode::kNullSpace, ReachMode::kGuided,    ReachMode::kWholeBodyNullLimit};
  return modes;
}

void SetReachMode(ReachMode m, PlannerParams* p) {
  p->guide = GuideMode::kNone;
  p->limit_nullspace_below = 0;
  switch (m) {
    case ReachMode::kPaper:
      p->method = PlannerMethod::kPotentialField;
      SetPaperMode(p);
      break;
    case ReachMode::kWholeBody:
      p->method = PlannerMethod::kPotentialField;
      SetWholeBodyMode(p);
      break;
    case ReachMode::kHardLimit:
      p->method = PlannerMethod::kHardLimit;
      SetPaperMode(p);
      break;
    case ReachMode::kNullSpace:
      p->method = PlannerMethod::kNullSpace;
      SetPaperMode(p);
      break;
    case ReachMode::kGuided:
      p->method = PlannerMethod::kPotentialField;
      SetWholeBodyMode(p);
      p->guide = GuideMode::kGlobal;
      p->limit_nullspace_below = 0.8;
      p->escape = EscapeMode::kNone;  // a stall replans instead of circulating
      break;
    case ReachMode::kWholeBodyNullLimit:
      p->method = PlannerMethod::kPotentialField;
      SetWholeBodyMode(p);
      p->limit_nullspace_below = 0.8;
      break;
  }
}

Scenario ReachBaseScenario() {
  Scenario sc = LoadScenario("wholebody-demo");
  sc.obstacles.clear();
  sc.sim.duration = 20.0;
  sc.target = TargetSpec();
  sc.target.position = TipPosition(sc.robot, sc.initial_q);
  return sc;
}

Scenario ReachTaskScenario(const Scenario& base, const ReachTask& task) {
  Scenario sc = base;
  sc.obstacles.clear();
  for (const Obstacle& o : task.obstacles)
    sc.obstacles.push_back(WorldObstacle::Sphere(o.center, o.radius));
  sc.target = TargetSpec();
  sc.target.position = task.target;
  sc.sim.seed = task.seed;
  return sc;
}

ReachOutcome RunReach(const Scenario& sc) {
  Simulation sim(sc);
  std::string error;
  if (!sim.Start(&error)) throw std::runtime_error("reach run: " + error);
  ReachOutcome o;
  const long long total = sim.TotalCycles();
  for (long long c = 0; c < total; ++c) {
    sim.Step();
    if (o.time_to_reach < 0 && (sim.reading().tip - sim.target()).norm() <= kReachTolerance)
      o.time_to_reach = sim.time();
  }
  sim.Stop();
  const RunMetrics& m = sim.metrics();
  o.final_error = m.final_tip_error;
  o.min_clearance = m.min_clearance;
  o.contact = m.collision_cycles > 0;
  o.reached = !o.contact && o.final_error <= kReachTolerance;
  const GuideStats& g = sim.guide_stats();
  o.plans = g.plans;
  o.replans = g.replans;
  o.failures = g.failures;
  o.plan_ms = g.plan_ms;
  for (const GuideEvent& e : sim.guide_events())
    if (e.kind == EventKind::kGuideNoPath) o.guide_message = e.detail;
  return o;
}

}  // namespace tendril
