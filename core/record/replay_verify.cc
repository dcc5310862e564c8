#include "core/record/replay_verify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/planner/planner.h"
#include "core/record/recorded_world.h"
#include "core/world/world.h"

namespace tendril {

VerifyResult VerifyRecording(const Recording& rec, const std::vector<Scenario>& parts) {
  VerifyResult result;
  // Cycles where a new simulation (and so a fresh planner memory) began: parts and resets.
  std::vector<size_t> restarts;
  for (const RecordedScenario& s : rec.scenarios) restarts.push_back(s.first_cycle);
  for (const RecordedEvent& e : rec.events) {
    if (e.kind == EventKind::kReset) restarts.push_back(e.cycle_index);
  }
  std::sort(restarts.begin(), restarts.end());
  size_t next_restart = 0;
  // A file that starts mid-run: its first cycle is later than a run's first (t = 0). Until the
  // next restart the planner's memory is unknown (docs/CONVENTIONS.md, Recordings: failures).
  size_t unknown_memory_end = 0;
  if (!rec.cycles.empty() && !parts.empty() && rec.cycles[0].time > 0.5 * parts[0].sim.dt) {
    result.started_at_s = rec.cycles[0].time;
    const auto later = std::upper_bound(restarts.begin(), restarts.end(), size_t{0});
    unknown_memory_end = later == restarts.end() ? rec.cycles.size() : *later;
  }

  std::unique_ptr<PlannerWorkspace> ws;
  PlannerMemory memory;
  // Obstacles of other kinds than the sphere: as the obstacle table in effect recorded them
  // (record type 11, the scene the planner saw), else, in recordings without tables, as the
  // part's scenario says, on the simulation's clock (cycles since the last restart times dt).
  std::unique_ptr<World> world;
  std::unique_ptr<World> table_world;
  const RecordedObstacleTable* table_built = nullptr;
  RecordedWorld geometry;
  std::vector<Obstacle> spheres;
  auto scene_scratch = std::make_unique<SceneQueryScratch>();
  size_t clock_start = 0;
  size_t part = parts.size();  // none yet
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    const RecordedCycle& c = rec.cycles[i];
    const size_t p = std::min(rec.ScenarioIndexOf(i), parts.size() - 1);
    const Scenario& sc = parts[p];
    if (p != part || static_cast<int>(c.obstacles.size()) > ws->max_obstacles()) {
      part = p;
      ws = std::make_unique<PlannerWorkspace>(sc.robot, static_cast<int>(c.obstacles.size()));
      world = std::make_unique<World>(sc);
    }
    bool restart = false;
    while (next_restart < restarts.size() && restarts[next_restart] <= i) {
      restart = restart || restarts[next_restart] == i;
      ++next_restart;
    }
    if (restart) {
      memory.Reset();
      clock_start = i;
    }
    world->Advance(static_cast<long long>(i - clock_start) * sc.sim.dt);
    const GeometryScene* scene = world->scene();
    const int* scene_ids = world->scene_ids().data();
    spheres = c.obstacles;
    if (const RecordedObstacleTable* table = rec.TableAt(i)) {
      if (table != table_built) {
        // Where the planner saw them at the table's time, as it was placed then.
        Scenario recorded;
        recorded.obstacles = table->obstacles;
        geometry.AttachGeometry(sc, &recorded.obstacles);
        table_world = std::make_unique<World>(recorded);
        table_world->Advance(table->time);
        table_built = table;
      }
      scene = table_world->scene();
      scene_ids = table_world->scene_ids().data();
      // The spheres by their ids (what the escape follows).
      size_t sphere = 0;
      for (const WorldObstacle& o : table->obstacles) {
        if (o.kind() == ObstacleKind::kSphere && sphere < spheres.size())
          spheres[sphere++].id = o.id;
      }
    }

    PlannerInput in;
    in.q = &c.q;
    // A run that planned on an estimator (record type 8): the planner saw its state.
    if (const RecordedEstimate* e = rec.EstimateAt(i)) in.q = &e->q;
    in.tip_measured = c.tip;
    in.target = c.target;
    in.obstacles = spheres.data();
    in.num_obstacles = static_cast<int>(spheres.size());
    in.scene = scene;
    in.scene_scratch = scene_scratch.get();
    in.scene_ids = scene_ids;
    in.dt = sc.sim.dt;
    // A guided cycle (record type 10): the attraction followed this carrot.
    const RecordedCarrot* carrot = rec.CarrotAt(i);
    in.guide = carrot ? &carrot->carrot : nullptr;
    const PlannerParams& params = rec.ParamsAt(i, sc.planner);
    PlanStep(sc.robot, params, in, ws.get(), &memory);
    const PlannerOutput& out = ws->out;
    ++result.cycles;

    char what[160] = "";
    // While holding, the command is the hold ramp, not the planner's output.
    const double qdot_error = c.hold ? 0.0 : (out.qdot - c.qdot).cwiseAbs().maxCoeff();
    result.max_qdot_error = std::max(result.max_qdot_error, qdot_error);
    if (qdot_error != 0) {
      std::snprintf(what, sizeof what, "qdot differs by %.3g", qdot_error);
    } else if (out.w != c.w) {
      std::snprintf(what, sizeof what, "w(x) %.17g, recorded %.17g", out.w, c.w);
    } else if (out.min_rho != c.min_rho && !(std::isinf(out.min_rho) && std::isinf(c.min_rho))) {
      std::snprintf(what, sizeof what, "min rho %.17g, recorded %.17g", out.min_rho, c.min_rho);
    } else if (out.active_repulsions != c.active_repulsions) {
      std::snprintf(what, sizeof what, "%d active repulsions, recorded %d", out.active_repulsions,
                    c.active_repulsions);
    }
    if (what[0] != 0 && i < unknown_memory_end) {
      if (result.unverified++ == 0) {
        result.first_unverified = static_cast<long long>(i);
        result.unverified_detail = what;
      }
    } else if (what[0] != 0) {
      if (result.mismatches++ == 0) {
        result.first_mismatch = static_cast<long long>(i);
        result.first_detail = what;
        if (params.guide == GuideMode::kGlobal && rec.carrots.empty()) {
          result.first_detail +=
              " (a guided run without carrot records: written before they were recorded)";
        }
      }
    }
  }
  return result;
}

}  // namespace tendril
