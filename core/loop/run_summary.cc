#include "core/loop/run_summary.h"

#include "core/base/json_writer.h"
#include "core/loop/reach_verdict.h"

namespace tendril {
namespace {

// The global guide's counts and events (docs/CONVENTIONS.md, Global guide: in the loop).
void WriteGuide(JsonWriter& w, const Simulation& sim) {
  const GuideStats& g = sim.guide_stats();
  w.Key("guide").BeginObject();
  w.Field("plans", g.plans).Field("replans", g.replans).Field("failures", g.failures);
  w.Field("median_plan_ms", g.MedianPlanMs());
  w.Field("over_budget", g.over_budget);
  w.Key("events").BeginArray();
  for (const GuideEvent& e : sim.guide_events()) {
    w.BeginObject()
        .Field("kind", GuideEventName(e.kind))
        .Field("detail", e.detail)
        .Field("at_s", e.time_s);
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

}  // namespace

void WriteRunSummary(std::ostream& os, const Simulation& sim, const RunSummaryExtras* extras) {
  const RunMetrics& m = sim.metrics();
  const CycleTimeStats ct = m.CycleTimes();
  JsonWriter w(os);
  w.BeginObject();
  w.Field("scenario", sim.scenario().name);
  w.Field("planner", PlannerMethodName(sim.params().method));
  w.Field("plant", sim.plant().Name());
  w.Field("robot", sim.robot().name);
  w.Field("cycles", m.cycles);
  w.Field("duration_s", sim.time());
  // null where nothing was measured: no obstacle, or only empty point sets.
  w.Key("min_clearance_m");
  m.HasClearance() ? w.Value(m.min_clearance) : w.Null();
  w.Key("min_backbone_distance_m");
  m.HasClearance() ? w.Value(m.min_backbone_distance) : w.Null();
  w.Field("collisions", m.collisions);
  w.Field("collision_time_s", m.collision_cycles * sim.scenario().sim.dt);
  w.Field("final_tip_error_m", m.final_tip_error);
  const ReachVerdict verdict = JudgeReach(sim);
  w.Key("target_reached");
  verdict.judged ? w.Value(verdict.reached) : w.Null();
  w.Field("reach_tolerance_m", verdict.tolerance);
  if (verdict.judged && !verdict.reached) w.Field("miss_reason", verdict.reason);
  w.Field("max_tip_error_m", m.max_tip_error);
  w.Field("max_tendon_strain", m.max_strain);
  w.Field("limit_violations", m.limit_violations);
  w.Field("tendon_jerk_rms", m.TendonJerkRms());
  w.Field("base_travel_m", m.base_travel);
  w.Field("local_minimum_events", sim.planner_memory().local_minimum_events);
  w.Key("cycle_time_us").BeginObject();
  w.Field("median", ct.median_us).Field("p99", ct.p99_us).Field("max", ct.max_us);
  w.EndObject();
  if (extras && extras->faults) {
    extras->faults(w);
  } else {
    w.Key("faults").BeginArray();
    for (const LoggedEvent& f : sim.faults()) {
      w.BeginObject().Field("name", f.name()).Field("detail", f.detail).Field("at_s", f.time_s);
      w.EndObject();
    }
    w.EndArray();
  }
  if (sim.params().guide != GuideMode::kNone || sim.guide_stats().plans > 0) WriteGuide(w, sim);
  if (extras && extras->fields) extras->fields(w);
  w.EndObject();
}

}  // namespace tendril
