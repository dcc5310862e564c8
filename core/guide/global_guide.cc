#include "core/guide/global_guide.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/guide/motion_check.h"
#include "core/model/kinematics.h"

namespace tendril {
namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* GuideStatusName(GuideStatus s) {
  switch (s) {
    case GuideStatus::kFound:
      return "found";
    case GuideStatus::kTargetInObstacle:
      return "target inside obstacle";
    case GuideStatus::kStartInCollision:
      return "start too close to obstacle";
    case GuideStatus::kOutsideWorkspace:
      return "target outside the workspace";
    case GuideStatus::kNoClearGoal:
      return "no clear goal configuration";
    case GuideStatus::kNoPathInTime:
      return "no path found in time";
  }
  return "?";
}

int FirstBlockedMotion(const PlanningSpace& space, const ClearanceField& field,
                       const std::vector<VecQ>& waypoints, double margin, double resolution) {
  for (size_t i = 0; i + 1 < waypoints.size(); ++i)
    if (!CheckMotion(space, field, waypoints[i], waypoints[i + 1], margin, resolution).valid)
      return static_cast<int>(i);
  return -1;
}

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string Format(const char* fmt, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

// OMPL states hold the free DOFs in metric coordinates y_k = w_i q_i (i = free_index(k)), so
// that OMPL's Euclidean distance is about metres of body motion (docs/CONVENTIONS.md, Global
// guide: metric). Locked DOFs come from the space's reference.
class StateMap {
 public:
  explicit StateMap(const PlanningSpace& space) : space_(space) {}
  void ToState(const VecQ& q, ob::State* s) const {
    auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int k = 0; k < space_.num_free(); ++k) {
      const int i = space_.free_index(k);
      v[k] = space_.weights()[i] * q[i];
    }
  }
  VecQ ToQ(const ob::State* s) const {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    VecQ q = space_.reference();
    for (int k = 0; k < space_.num_free(); ++k) {
      const int i = space_.free_index(k);
      q[i] = v[k] / space_.weights()[i];
    }
    return q;
  }

 private:
  const PlanningSpace& space_;
};

// Everything one plan's checks share; counts clearance evaluations.
struct CheckContext {
  const PlanningSpace& space;
  const ClearanceField& field;
  const StateMap& map;
  double margin;
  double resolution;
  long long evaluations = 0;
};

class CertifiedMotionValidator : public ob::MotionValidator {
 public:
  CertifiedMotionValidator(const ob::SpaceInformationPtr& si, CheckContext* ctx)
      : ob::MotionValidator(si), ctx_(ctx) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const MotionCheckResult r = Check(s1, s2);
    r.valid ? ++valid_ : ++invalid_;
    return r.valid;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const MotionCheckResult r = Check(s1, s2);
    if (!r.valid) {
      if (last_valid.first)
        si_->getStateSpace()->interpolate(s1, s2, r.last_valid, last_valid.first);
      last_valid.second = r.last_valid;
    }
    r.valid ? ++valid_ : ++invalid_;
    return r.valid;
  }

 private:
  MotionCheckResult Check(const ob::State* s1, const ob::State* s2) const {
    const MotionCheckResult r = CheckMotion(ctx_->space, ctx_->field, ctx_->map.ToQ(s1),
                                            ctx_->map.ToQ(s2), ctx_->margin, ctx_->resolution);
    ctx_->evaluations += r.evaluations;
    return r;
  }
  CheckContext* ctx_;
};

// Uniform samples from the guide's own seed, so a plan does not depend on OMPL's process-wide
// random state (the same seed gives the same path, whatever was planned before).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

void QuietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

// "obstacle K": K counts from 1 in the field's (the world's) order, as the GUI's Obstacles list,
// its Metrics and the CSV's obsK columns number them (docs/CONVENTIONS.md, Global guide: no path).
std::string ObstacleName(int index) {
  return index < 0 ? std::string("an obstacle") : "obstacle " + std::to_string(index + 1);
}

GuidePath Fail(GuidePath path, GuideStatus status, int obstacle, std::string message) {
  path.status = status;
  path.obstacle = obstacle;
  path.message = "no path: " + message;
  return path;
}

// Stage 1: the tip's body needs its radius plus the margin around the target.
bool TargetInObstacle(const RobotModel& model, const GuideParams& params, const Vec3& target,
                      const ClearanceField& field, GuidePath* path) {
  int nearest = -1;
  const double need = model.segments.back().body_radius + params.margin;
  const double d = field.PointClearance(target, &nearest);
  if (d >= need) return false;
  std::string m = d < 0 ? "target inside " + ObstacleName(nearest)
                        : Format("target within %.1f mm of ", need * 1e3) + ObstacleName(nearest);
  *path = Fail(std::move(*path), GuideStatus::kTargetInObstacle, nearest, m);
  return true;
}

// Stage 1b: from a start nearer than the margin, steps up the clearance gradient (finite
// differences in the metric coordinates) until it is clear by the margin, each step's motion
// certified to keep at least c_start - escape_slack. Writes the configurations after each
// step (the last one is clear by the margin).
bool EscapeStart(const PlanningSpace& space, const ClearanceField& field, const GuideParams& params,
                 const VecQ& start, double c_start, std::vector<VecQ>* steps,
                 long long* evaluations) {
  constexpr int kMaxSteps = 40;
  constexpr double kH = 1e-5;  // finite-difference step [metric units]
  const double keep = c_start - params.escape_slack;
  const double resolution = params.resolution_fraction * params.margin;
  const double want = params.margin * 1.05;
  const VecQ& w = space.weights();
  VecQ q = start;
  double c = c_start;
  double step = 0.1 * params.margin;  // metric units, about metres of body motion
  for (int it = 0; it < kMaxSteps && c < want; ++it) {
    VecQ g = VecQ::Zero(q.size());
    for (int k = 0; k < space.num_free(); ++k) {
      const int i = space.free_index(k);
      VecQ qh = q;
      const double dq = (qh[i] + kH / w[i] <= space.upper(k) ? 1 : -1) * kH / w[i];
      qh[i] += dq;
      g[i] = (field.Clearance(qh) - c) / (dq * w[i]);  // dc/dy
    }
    *evaluations += space.num_free();
    const double gn = g.norm();
    if (!(gn > 0)) return false;
    VecQ next = q;
    for (int k = 0; k < space.num_free(); ++k) {
      const int i = space.free_index(k);
      next[i] += step * g[i] / gn / w[i];
    }
    space.Clamp(&next);
    const MotionCheckResult r = CheckMotion(space, field, q, next, keep, resolution, c);
    *evaluations += r.evaluations;
    if (!r.valid) {
      step *= 0.5;
      continue;
    }
    q = next;
    steps->push_back(q);
    c = field.Clearance(q);
    ++*evaluations;
  }
  return c >= want;
}

// Stage 1c: the start clear by the margin, or backed away to a configuration that is (its
// steps in *escape). False: *path says why not.
bool PrepareStart(const PlanningSpace& space, const ClearanceField& field,
                  const GuideParams& params, const VecQ& start, std::vector<VecQ>* escape,
                  GuidePath* path) {
  int nearest = -1;
  const double c_start = field.Clearance(start, &nearest);
  if (c_start >= params.margin) return true;
  path->escaped = params.escape_start && c_start > params.escape_slack &&
                  EscapeStart(space, field, params, start, c_start, escape, &path->evaluations);
  if (path->escaped) return true;
  *path = Fail(std::move(*path), GuideStatus::kStartInCollision, nearest,
               Format("start %.1f mm from ", c_start * 1e3) + ObstacleName(nearest) +
                   Format(", margin %.1f mm", params.margin * 1e3));
  return false;
}

// Stage 0: inputs from callers (GUI, files, the command line) are checked, not trusted.
void ValidateInputs(const RobotModel& model, const GuideParams& p, const VecQ& start,
                    const Vec3& target) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("global guide: " + what); };
  if (start.size() != model.dof())
    fail("start has " + std::to_string(start.size()) + " entries, the robot " +
         std::to_string(model.dof()));
  if (!start.allFinite()) fail("start is not finite");
  if (!target.allFinite()) fail("target is not finite");
  if (!(p.margin > 0)) fail("margin must be > 0");
  if (!(p.time_budget > 0)) fail("time_budget must be > 0");
  if (!(p.resolution_fraction > 0 && p.resolution_fraction <= 1))
    fail("resolution_fraction must be in (0, 1]");
  if (!(p.range > 0)) fail("range must be > 0");
  if (!(p.waypoint_spacing > 0)) fail("waypoint_spacing must be > 0");
  if (!(p.escape_slack >= 0)) fail("escape_slack must be >= 0");
  if (p.goals.seeds < 1 || p.goals.max_goals < 1) fail("goals.seeds and max_goals must be >= 1");
  if (!(p.goals.ik.tolerance > 0)) fail("goals.ik.tolerance must be > 0");
}

// Stage 4a: a straight motion to the nearest goal (in the metric) that one proves clear; the
// search's random detours would only have to be shortened back to it.
bool DirectMotion(const std::vector<VecQ>& goals, const VecQ& start, CheckContext* ctx,
                  std::vector<VecQ>* out) {
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < goals.size(); ++i)
    order.emplace_back((goals[i] - start).cwiseProduct(ctx->space.weights()).norm(), i);
  std::sort(order.begin(), order.end());
  for (const auto& [d, i] : order) {
    const MotionCheckResult r =
        CheckMotion(ctx->space, ctx->field, start, goals[i], ctx->margin, ctx->resolution);
    ctx->evaluations += r.evaluations;
    if (r.valid) {
      *out = {start, goals[i]};
      return true;
    }
  }
  return false;
}

// Stage 4: RRTConnect from the start to the goals within the time left.
bool Search(const GuideParams& params, const std::vector<VecQ>& goals, const VecQ& start,
            CheckContext* ctx, double seconds, std::vector<VecQ>* out) {
  if (DirectMotion(goals, start, ctx, out)) return true;
  const PlanningSpace& space = ctx->space;
  auto rv = std::make_shared<ob::RealVectorStateSpace>(space.num_free());
  ob::RealVectorBounds bounds(space.num_free());
  for (int k = 0; k < space.num_free(); ++k) {
    const double w = space.weights()[space.free_index(k)];
    bounds.setLow(k, w * space.lower(k));
    bounds.setHigh(k, w * space.upper(k));
  }
  rv->setBounds(bounds);
  const auto seed = static_cast<std::uint32_t>(params.seed * 2654435761u + 1);
  rv->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(rv);
  si->setStateValidityChecker([ctx](const ob::State* s) {
    ++ctx->evaluations;
    return ctx->field.Clearance(ctx->map.ToQ(s)) >= ctx->margin;
  });
  si->setMotionValidator(std::make_shared<CertifiedMotionValidator>(si, ctx));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(rv);
  ctx->map.ToState(start, s.get());
  pdef->addStartState(s);
  auto goal = std::make_shared<ob::GoalStates>(si);
  for (const VecQ& g : goals) {
    ctx->map.ToState(g, s.get());
    goal->addState(s);
  }
  pdef->setGoal(goal);

  og::RRTConnect planner(si);
  planner.setRange(params.range);
  planner.setProblemDefinition(pdef);
  planner.setup();
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(seconds));
  long long iterations = 0;
  const long long cap = params.max_iterations;
  ob::PlannerTerminationCondition ptc(
      [&] { return (cap > 0 && ++iterations > cap) || Clock::now() >= deadline; });
  if (planner.solve(ptc) != ob::PlannerStatus::EXACT_SOLUTION) return false;
  auto* p = pdef->getSolutionPath()->as<og::PathGeometric>();
  out->clear();
  for (const ob::State* st : p->getStates()) out->push_back(ctx->map.ToQ(st));
  return true;
}

// Stage 5a: random shortcuts between waypoints (the guide's own generator: deterministic).
void Shorten(const GuideParams& params, CheckContext* ctx, Clock::time_point deadline,
             std::vector<VecQ>* wp) {
  std::uint64_t rng = params.seed ^ 0x5DEECE66Dull;
  for (int a = 0; a < params.shortcut_attempts && wp->size() > 2; ++a) {
    if (Clock::now() >= deadline) break;
    const size_t n = wp->size();
    size_t i = static_cast<size_t>(UniformUnit(&rng) * n);
    size_t j = static_cast<size_t>(UniformUnit(&rng) * n);
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    const MotionCheckResult r =
        CheckMotion(ctx->space, ctx->field, (*wp)[i], (*wp)[j], ctx->margin, ctx->resolution);
    ctx->evaluations += r.evaluations;
    if (r.valid)
      wp->erase(wp->begin() + static_cast<long>(i) + 1, wp->begin() + static_cast<long>(j));
  }
}

// Stage 5b: waypoints at most `spacing` apart (motion bound), so that the tip curve follows the
// arm and a follower's carrot moves smoothly. Sub-pieces of a certified line are certified.
void Densify(const PlanningSpace& space, double spacing, std::vector<VecQ>* wp, double* length) {
  std::vector<VecQ> out;
  *length = 0;
  for (size_t i = 0; i + 1 < wp->size(); ++i) {
    const double d = space.MotionBound((*wp)[i], (*wp)[i + 1]);
    *length += d;
    const int pieces = std::max(1, static_cast<int>(std::ceil(d / spacing)));
    for (int k = 0; k < pieces; ++k)
      out.push_back((*wp)[i] + (static_cast<double>(k) / pieces) * ((*wp)[i + 1] - (*wp)[i]));
  }
  out.push_back(wp->back());
  *wp = std::move(out);
}

}  // namespace

GuidePath PlanGuidePath(const RobotModel& model, const PlannerParams& params_planner,
                        const GuideParams& params, const VecQ& start, const Vec3& target,
                        const ClearanceField& field) {
  QuietOmpl();
  const Clock::time_point t0 = Clock::now();
  const Clock::time_point deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(params.time_budget));
  const PlanningSpace space(model, params_planner, start, params.space);
  GuidePath path;
  path.metric = space.weights();
  path.target = target;
  auto finish = [&](GuidePath p) {
    p.plan_ms = MsSince(t0);
    return p;
  };

  // 1. Target and start.
  ValidateInputs(model, params, start, target);
  if (TargetInObstacle(model, params, target, field, &path)) return finish(std::move(path));
  std::vector<VecQ> escape;  // configurations backing away from a too near obstacle
  if (!PrepareStart(space, field, params, start, &escape, &path)) return finish(std::move(path));
  const VecQ from = path.escaped ? escape.back() : start;  // where the search starts

  // 2. Goal configurations.
  GoalSamplingOptions gopt = params.goals;
  gopt.margin = params.margin;
  gopt.seed = params.seed;
  const GoalSamplingResult goals =
      SampleGoalConfigurations(model, space, field, target, from, gopt);
  path.goals_ms = MsSince(t0);
  path.goals = static_cast<int>(goals.goals.size());
  if (goals.converged == 0)
    return finish(Fail(std::move(path), GuideStatus::kOutsideWorkspace, -1,
                       Format("target outside the workspace (tip at best %.1f mm from it)",
                              goals.best_tip_error * 1e3)));
  if (goals.goals.empty())
    return finish(Fail(std::move(path), GuideStatus::kNoClearGoal, goals.blocking_obstacle,
                       "every configuration reaching the target is within the margin of " +
                           ObstacleName(goals.blocking_obstacle)));

  // 3. Search, then shorten in the time left.
  const StateMap map(space);
  CheckContext ctx{space, field, map, params.margin, params.resolution_fraction * params.margin};
  const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
  const bool searched = left > 0 && Search(params, goals.goals, from, &ctx, left, &path.waypoints);
  path.search_ms = MsSince(t0) - path.goals_ms;
  if (!searched) {
    path.evaluations += ctx.evaluations;
    return finish(Fail(std::move(path), GuideStatus::kNoPathInTime, -1,
                       Format("no path found within %.0f ms", params.time_budget * 1e3) +
                           (params.max_iterations > 0
                                ? " or " + std::to_string(params.max_iterations) + " iterations"
                                : std::string())));
  }
  path.waypoints.front() = from;  // bit-exact (the metric map rounds)
  Shorten(params, &ctx, deadline, &path.waypoints);
  if (path.escaped) {  // start, then every escape step but the last (the search's first)
    escape.insert(escape.begin(), start);
    path.waypoints.insert(path.waypoints.begin(), escape.begin(), escape.end() - 1);
  }
  Densify(space, params.waypoint_spacing, &path.waypoints, &path.length);
  path.evaluations += ctx.evaluations;

  // 4. The tip curve.
  KinematicsWorkspace kin;
  for (const VecQ& q : path.waypoints) {
    UpdateKinematics(model, q, &kin);
    path.tip_curve.push_back(PointPosition(kin, model.num_segments() - 1, 1.0));
  }
  path.status = GuideStatus::kFound;
  path.message = "path found";
  return finish(std::move(path));
}

}  // namespace tendril
