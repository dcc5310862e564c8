#include "core/guide/reach_task.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/guide/clearance.h"
#include "core/guide/goal_configurations.h"
#include "core/model/kinematics.h"

namespace tendril {
namespace {

constexpr int kMaxTargetDraws = 1000;

double Uniform(std::uint64_t* rng, double lo, double hi) {
  return lo + UniformUnit(rng) * (hi - lo);
}

Vec3 Tip(const RobotModel& model, const VecQ& q) {
  KinematicsWorkspace kin;
  UpdateKinematics(model, q, &kin);
  return PointPosition(kin, model.num_segments() - 1, 1.0);
}

// A configuration with the base of `start` and every tendon within `fraction` of its limit.
VecQ RandomGoal(const RobotModel& model, const PlannerParams& params, const VecQ& start,
                double fraction, std::uint64_t* rng) {
  VecQ q = start;
  for (int i = 0; i < model.num_segments(); ++i) {
    const double L = model.segments[i].normal_length;
    const double dl = fraction * StrainLimit(model, params, i) * L;
    for (int j = 0; j < 3; ++j) q[TendonIndex(i, j)] = Uniform(rng, L - dl, L + dl);
  }
  return q;
}

// A sphere centre near the segment a -> b: a point at 15-85 % of it, moved sideways by up to
// `offset` in a random direction normal to it.
Vec3 NearLine(const Vec3& a, const Vec3& b, double offset, std::uint64_t* rng) {
  const Vec3 axis = (b - a).normalized();
  const Vec3 any = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 n1 = axis.cross(any).normalized();
  const Vec3 n2 = axis.cross(n1);
  const double u = Uniform(rng, 0.15, 0.85);
  const double angle = Uniform(rng, 0, 2 * M_PI);
  const double r = offset * std::sqrt(UniformUnit(rng));
  return a + u * (b - a) + r * (std::cos(angle) * n1 + std::sin(angle) * n2);
}

}  // namespace

ReachTask GenerateReachTask(const RobotModel& model, const PlannerParams& params, const VecQ& start,
                            std::uint64_t seed, const ReachTaskOptions& options) {
  ReachTask task;
  task.seed = seed;
  task.start = start;
  task.start_tip = Tip(model, start);
  std::uint64_t rng = seed * 0x9E3779B97F4A7C15ull + 12345;
  for (int draw = 0;; ++draw) {
    if (draw == kMaxTargetDraws)
      throw std::invalid_argument("reach task: no obstacles fit the options after " +
                                  std::to_string(kMaxTargetDraws) + " targets");
    task.goal = RandomGoal(model, params, start, options.strain_fraction, &rng);
    task.target = Tip(model, task.goal);
    if ((task.target - task.start_tip).norm() < options.min_target_distance) continue;
    const int wanted =
        options.min_obstacles +
        static_cast<int>(UniformUnit(&rng) * (options.max_obstacles - options.min_obstacles + 1));
    task.obstacles.clear();
    for (int attempt = 0;
         attempt < options.max_attempts && static_cast<int>(task.obstacles.size()) < wanted;
         ++attempt) {
      Obstacle ob;
      ob.radius = options.obstacle_radius;
      ob.center = NearLine(task.start_tip, task.target, options.max_line_offset, &rng);
      const SphereClearance one(model, {ob});
      if (one.Clearance(start) < options.min_clearance) continue;
      if (one.Clearance(task.goal) < options.min_clearance) continue;
      task.obstacles.push_back(ob);
    }
    if (static_cast<int>(task.obstacles.size()) == wanted) return task;
  }
}

}  // namespace tendril
