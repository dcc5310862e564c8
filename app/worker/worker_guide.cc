// PlannerWorker's global guide between cycles (docs/CONVENTIONS.md, Global guide: in the loop):
// the Simulation only says whether it wants a path (guide_replan_reason); the guide thread plans,
// and a result is re-checked against the world of now before SetGuidePath adopts it. Nothing
// here allocates unless a request goes out or a result comes in.
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "app/worker/planner_worker.h"
#include "core/loop/guide_clearance.h"

namespace tendril::app {

void PlannerWorker::GuideBetweenCycles() {
  if (sim_->params().guide != GuideMode::kGlobal) return;
  if (guide_in_flight_) {
    GuideResult result;
    if (!guide_thread_.TryTakeResult(&result)) return;
    guide_in_flight_ = false;
    if (result.generation == guide_generation_ && result.path) AdoptGuide(result);
    return;
  }
  if (sim_->guide_replan_reason() == GuideReplanReason::kNone) return;
  if (sim_->time() < guide_next_request_s_) return;
  RequestGuide();
}

void PlannerWorker::RequestGuide() {
  auto request = std::make_unique<GuideRequest>();
  request->scenario = LiveScenario();
  request->params = sim_->params();
  request->start = sim_->reading().q;
  request->target = sim_->world().target();
  request->world = sim_->world();
  request->seed =
      sim_->scenario().sim.seed * 1000003ULL + static_cast<std::uint64_t>(guide_plans_ + 1);
  request->generation = guide_generation_;
  if (!guide_thread_.TryRequest(&request)) return;  // busy or locked: asked again next cycle
  guide_in_flight_ = true;
  guide_next_request_s_ = sim_->time() + kGuideMinPlanInterval;
}

void PlannerWorker::AdoptGuide(const GuideResult& result) {
  const GuidePath& path = *result.path;
  ++guide_plans_;
  guide_last_ms_ = path.plan_ms;
  if (!path.found()) {
    ++guide_failures_;
    guide_next_request_s_ = sim_->time() + kGuideRetryInterval;
    if (std::strcmp(guide_message_, path.message.c_str()) != 0)
      Event(EventKind::kGuide, path.message);
    std::snprintf(guide_message_, sizeof guide_message_, "%s", path.message.c_str());
    return;
  }
  // The world moved while the plan was on its way: adopt the path only if it is still clear.
  if (!SamePlaces(result.world, sim_->world())) {
    const double margin = kGuideRecheckFraction * sim_->params().guide_margin;
    const std::unique_ptr<ClearanceField> field = MakeClearanceField(sim_->robot(), sim_->world());
    const PlanningSpace space(sim_->robot(), sim_->params(), path.waypoints.front());
    if (FirstBlockedMotion(space, *field, path.waypoints, margin, 0.1 * margin) >= 0) {
      ++guide_failures_;
      std::snprintf(guide_message_, sizeof guide_message_, "stale: the path is blocked now");
      Event(EventKind::kGuide, guide_message_);
      return;
    }
  }
  sim_->SetGuidePath(result.path);
  ++guide_path_seq_;
  std::snprintf(guide_message_, sizeof guide_message_, "plan: %d waypoints, %.1f ms",
                static_cast<int>(path.waypoints.size()), path.plan_ms);
  Event(EventKind::kGuide, guide_message_);
}

void PlannerWorker::FillGuide(Snapshot* s) const {
  GuideView& g = s->guide;
  g.active = sim_->params().guide == GuideMode::kGlobal;
  g.planning = guide_in_flight_;
  const std::shared_ptr<const GuidePath> path = sim_->guide_path();
  g.following = g.active && path != nullptr;
  g.plans = guide_plans_;
  g.failures = guide_failures_;
  g.last_plan_ms = guide_last_ms_;
  std::memcpy(g.message, guide_message_, sizeof g.message);
  const uint64_t seq = g.following ? guide_path_seq_ : 0;
  if (g.path_seq == seq) return;  // the tip curve is copied only when the path changes
  g.path_seq = seq;
  g.tip_points = 0;
  if (!g.following) return;
  const std::vector<Vec3>& curve = path->tip_curve;
  const int n = static_cast<int>(curve.size());
  const int m = std::min(n, GuideView::kMaxTipPoints);
  for (int i = 0; i < m; ++i) {
    // Evenly subsampled, first and last kept.
    const int k = m > 1 ? static_cast<int>(static_cast<long long>(i) * (n - 1) / (m - 1)) : 0;
    g.tip_curve[i] = curve[k];
  }
  g.tip_points = m;
}

}  // namespace tendril::app
