// The global guide in a Simulation (docs/CONVENTIONS.md, Global guide: in the loop): replan
// triggers, headless plans with their simulated latency, the re-check of a late result and the
// carrot handed to PlanStep.
#include <algorithm>
#include <cstdio>

#include "core/guide/motion_check.h"
#include "core/guide/path_follower.h"
#include "core/loop/guide_clearance.h"
#include "core/loop/simulation.h"

namespace tendril {
namespace {

GuideParams MakeGuideParams(const PlannerParams& p, std::uint64_t seed) {
  GuideParams g;
  g.margin = p.guide_margin;
  g.max_iterations = p.guide_iterations;
  g.time_budget = 30;  // the iteration bound decides, so that a seed gives one path
  g.seed = seed;
  return g;
}

// Index of the first blocked motion of `path` from waypoint `from` on, or -1.
int BlockedFrom(const PlanningSpace& space, const ClearanceField& field, const GuidePath& path,
                int from, double margin) {
  const double resolution = 0.1 * margin;
  for (size_t i = static_cast<size_t>(std::max(from, 0)); i + 1 < path.waypoints.size(); ++i) {
    if (!CheckMotion(space, field, path.waypoints[i], path.waypoints[i + 1], margin, resolution)
             .valid)
      return static_cast<int>(i);
  }
  return -1;
}

std::string Format(const char* fmt, double a, double b = 0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

const char* GuideReplanReasonName(GuideReplanReason r) {
  switch (r) {
    case GuideReplanReason::kNone:
      return "none";
    case GuideReplanReason::kNoPath:
      return "no-path";
    case GuideReplanReason::kTargetMoved:
      return "target-moved";
    case GuideReplanReason::kObstacleOnPath:
      return "obstacle-on-path";
    case GuideReplanReason::kLocalMinimum:
      return "local-minimum";
    case GuideReplanReason::kStale:
      return "stale";
  }
  return "?";
}

double GuideStats::MedianPlanMs() const {
  if (plan_ms.empty()) return 0;
  std::vector<double> v = plan_ms;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

void Simulation::set_external_guide(bool external) { guide_->external = external; }
std::shared_ptr<const GuidePath> Simulation::guide_path() const { return guide_->path; }
GuideReplanReason Simulation::guide_replan_reason() const { return guide_->reason; }
const GuideStats& Simulation::guide_stats() const { return guide_->stats; }
const std::vector<GuideEvent>& Simulation::guide_events() const { return guide_->events; }

void Simulation::SetGuidePath(std::shared_ptr<const GuidePath> path) {
  // The target the path was planned for, not the one of now: a target that moved while the plan
  // was on its way still triggers the replan (guide_replan_distance) from where the path goes.
  const Vec3 target = path ? path->target : world_.target();
  InstallGuidePath(std::move(path), target);
  guide_->reason =
      GuideReplanReason::kNone;  // as an applied headless plan; the next cycle rechecks
}

void Simulation::InstallGuidePath(std::shared_ptr<const GuidePath> path, const Vec3& target) {
  GuideState& g = *guide_;
  g.progress = 0;
  g.progress_s = time_;
  g.carrot.at_end = false;
  g.minimum_events = memory_.local_minimum_events;
  TakePlaces(world_, &g.checked_world);
  g.path_target = target;
  if (!path || !path->found() || path->waypoints.empty()) {
    g.path.reset();
    g.space.reset();
    return;
  }
  g.space = std::make_unique<PlanningSpace>(scenario_.robot, params_, path->waypoints.front());
  g.path = std::move(path);
}

GuideReplanReason Simulation::GuideReplanNeeded() {
  GuideState& g = *guide_;
  const bool moved = (world_.target() - g.path_target).norm() > params_.guide_replan_distance;
  if (!g.path)
    return moved && g.stats.plans > 0 ? GuideReplanReason::kTargetMoved
                                      : GuideReplanReason::kNoPath;
  if (moved) return GuideReplanReason::kTargetMoved;
  if (memory_.local_minimum_events > g.minimum_events) return GuideReplanReason::kLocalMinimum;
  if (!g.carrot.at_end && time_ - g.progress_s > kGuideStallTime)
    return GuideReplanReason::kLocalMinimum;
  // An obstacle moved: is what is left of the path still clear? (checked every 20 cycles)
  if (cycle_ % 20 == 0 && !SamePlaces(g.checked_world, world_)) {
    TakePlaces(world_, &g.checked_world);
    const std::unique_ptr<ClearanceField> field = MakeClearanceField(scenario_.robot, world_);
    if (BlockedFrom(*g.space, *field, *g.path, g.progress,
                    kGuideRecheckFraction * params_.guide_margin) >= 0)
      return GuideReplanReason::kObstacleOnPath;
  }
  return g.reason == GuideReplanReason::kObstacleOnPath ? g.reason : GuideReplanReason::kNone;
}

void Simulation::PlanGuide(GuideReplanReason reason) {
  GuideState& g = *guide_;
  const std::unique_ptr<ClearanceField> field = MakeClearanceField(scenario_.robot, world_);
  const PlannerParams planning = GuidePlanningParams(scenario_.robot, params_);
  const std::uint64_t seed =
      scenario_.sim.seed * 1000003ULL + static_cast<std::uint64_t>(g.stats.plans + 1);
  auto path = std::make_shared<GuidePath>(PlanGuidePath(scenario_.robot, planning,
                                                        MakeGuideParams(params_, seed), reading_.q,
                                                        world_.target(), *field));
  ++g.stats.plans;
  if (reason != GuideReplanReason::kNoPath) ++g.stats.replans;
  g.stats.plan_ms.push_back(path->plan_ms);
  if (path->plan_ms > 1e3 * params_.guide_latency) ++g.stats.over_budget;
  g.next_plan_s = time_ + std::max(kGuideMinPlanInterval, params_.guide_latency);
  g.minimum_events = memory_.local_minimum_events;
  if (!path->found()) {
    ++g.stats.failures;
    g.next_plan_s = time_ + kGuideRetryInterval;
    g.path_target = world_.target();  // retried on a target move or after the interval
    if (path->message != g.last_message)
      g.events.push_back({time_, EventKind::kGuideNoPath, path->message});
    g.last_message = path->message;
    return;
  }
  g.last_message.clear();
  // "path found: 42 waypoints" for the first path (or the first after none was found), which
  // the reason's name "no-path" would make read like a failure; a replan names its reason.
  const std::string why = reason == GuideReplanReason::kNoPath
                              ? std::string("path found")
                              : std::string(GuideReplanReasonName(reason)) + ", new path";
  g.events.push_back({time_, EventKind::kGuidePlan,
                      why + ": " +
                          Format("%.0f waypoints, %.1f ms",
                                 static_cast<double>(path->waypoints.size()), path->plan_ms)});
  g.pending = std::move(path);
  g.pending_apply_s = time_ + params_.guide_latency;
  g.pending_target = world_.target();
  TakePlaces(world_, &g.pending_world);
  g.pending_reason = reason;
}

void Simulation::ApplyPendingGuide() {
  GuideState& g = *guide_;
  std::shared_ptr<const GuidePath> path = std::move(g.pending);
  g.pending.reset();
  // The world moved while the plan was on its way: use it only if it is still clear.
  if (!SamePlaces(g.pending_world, world_)) {
    const std::unique_ptr<ClearanceField> field = MakeClearanceField(scenario_.robot, world_);
    const PlanningSpace space(scenario_.robot, params_, path->waypoints.front());
    if (BlockedFrom(space, *field, *path, 0, kGuideRecheckFraction * params_.guide_margin) >= 0) {
      g.events.push_back(
          {time_, EventKind::kGuideStale, "the plan's path is blocked in the world of now"});
      g.reason = GuideReplanReason::kStale;
      return;
    }
  }
  InstallGuidePath(std::move(path), g.pending_target);
  g.reason = GuideReplanReason::kNone;
}

const GuideCarrot* Simulation::GuideCycle() {
  if (params_.guide != GuideMode::kGlobal) return nullptr;
  GuideState& g = *guide_;
  if (g.pending && time_ >= g.pending_apply_s) ApplyPendingGuide();
  if (!g.pending) {
    const GuideReplanReason r =
        g.reason == GuideReplanReason::kStale ? g.reason : GuideReplanNeeded();
    g.reason = r;
    // After a failure only a moved target (or the retry interval) starts a new plan.
    if (!g.external && r != GuideReplanReason::kNone && time_ >= g.next_plan_s) PlanGuide(r);
  }
  if (!g.path) return nullptr;
  const GuidePath& p = *g.path;
  FollowerOptions fo;
  fo.lookahead = params_.guide_lookahead;
  const Carrot c = FollowPath(p.waypoints, p.tip_curve, p.metric, reading_.q, g.progress, fo);
  if (c.piece > g.progress) g.progress_s = time_;
  g.progress = c.piece;
  g.carrot.q = c.q;
  g.carrot.at_end = c.at_end;
  g.carrot.tip = c.at_end ? world_.target() : c.tip;
  g.carrot.goal_tip = p.tip_curve.back();
  return &g.carrot;
}

}  // namespace tendril
