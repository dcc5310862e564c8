#include "core/guide/goal_configurations.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "core/model/kinematics.h"

namespace tendril {

double UniformUnit(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

double SolveTipIk(const RobotModel& model, const PlanningSpace& space, const Vec3& target,
                  const IkOptions& options, VecQ* q) {
  KinematicsWorkspace kin;
  Jac3 J(3, model.dof());
  Vec3 tip;
  const int last = model.num_segments() - 1;
  const VecQ& w = space.weights();
  double error = 1e9;
  for (int it = 0; it <= options.max_iterations; ++it) {
    UpdateKinematics(model, *q, &kin);
    PointJacobian(model, kin, last, 1.0, &tip, &J);
    Vec3 e = target - tip;
    error = e.norm();
    if (error <= options.tolerance || it == options.max_iterations) break;
    if (error > options.max_step) e *= options.max_step / error;
    // In metric coordinates y = W q the Jacobian is J W^-1; locked DOFs get no column.
    Jac3 Jy = Jac3::Zero(3, model.dof());
    for (int k = 0; k < space.num_free(); ++k) {
      const int i = space.free_index(k);
      Jy.col(i) = J.col(i) / w[i];
    }
    Mat3 A = Jy * Jy.transpose();
    A.diagonal().array() += options.damping * options.damping;
    const Vec3 x = A.ldlt().solve(e);
    for (int k = 0; k < space.num_free(); ++k) {
      const int i = space.free_index(k);
      (*q)[i] += Jy.col(i).dot(x) / w[i];
    }
    space.Clamp(q);
  }
  return error;
}

GoalSamplingResult SampleGoalConfigurations(const RobotModel& model, const PlanningSpace& space,
                                            const ClearanceField& field, const Vec3& target,
                                            const VecQ& start, const GoalSamplingOptions& options) {
  GoalSamplingResult r;
  std::uint64_t rng = options.seed;
  for (int s = 0; s < options.seeds && static_cast<int>(r.goals.size()) < options.max_goals; ++s) {
    VecQ q = start;
    if (s > 0) {
      for (int k = 0; k < space.num_free(); ++k)
        q[space.free_index(k)] =
            space.lower(k) + UniformUnit(&rng) * (space.upper(k) - space.lower(k));
    }
    space.Clamp(&q);
    const double error = SolveTipIk(model, space, target, options.ik, &q);
    r.best_tip_error = std::min(r.best_tip_error, error);
    if (error > options.ik.tolerance) continue;
    ++r.converged;
    int nearest = -1;
    if (field.Clearance(q, &nearest) >= options.margin)
      r.goals.push_back(q);
    else
      r.blocking_obstacle = nearest;
  }
  return r;
}

}  // namespace tendril
