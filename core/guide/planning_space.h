// The space the guide plans in (docs/CONVENTIONS.md, Global guide): the actuator vector q with
// the degrees of freedom the robot leaves free, inside bounds (tendons within their strain
// limits, the base within a box around the start), and a bound on how far any body point can
// move per unit of q-distance, which makes the motion check certain.
#pragma once

#include <array>

#include "core/base/types.h"
#include "core/model/robot_model.h"
#include "core/planner/planner_params.h"

namespace tendril {

struct PlanningSpaceOptions {
  bool plan_base = true;                 // plan the base DOFs the robot leaves free
  double base_translation_range = 0.05;  // the base moves at most this far from the start [m]
  double base_rotation_range = 0.35;     // each base angle stays this close to the start [rad]
};

// Groups of q whose columns share one bound of the Jacobian's norm: base translation, base
// rotation, then the three tendons of each segment.
inline constexpr int kBaseTranslationGroup = 0;
inline constexpr int kBaseRotationGroup = 1;
inline constexpr int GroupOfSegment(int segment) { return 2 + segment; }
inline constexpr int kMaxGroups = 2 + kMaxSegments;

class PlanningSpace {
 public:
  // Free DOFs, bounds and motion bounds for `model` under `params` (zeta), around `start`.
  PlanningSpace(const RobotModel& model, const PlannerParams& params, const VecQ& start,
                const PlanningSpaceOptions& options = {});

  int dof() const { return dof_; }
  int num_free() const { return num_free_; }
  // Index in q of the k-th free DOF.
  int free_index(int k) const { return free_[k]; }
  double lower(int k) const { return lower_[k]; }  // bounds of the k-th free DOF [m, rad]
  double upper(int k) const { return upper_[k]; }
  // Bound of |dx/dq_g| (operator norm of that group's Jacobian columns) for every backbone point
  // and every q in the box [m/m, m/rad].
  double group_bound(int group) const { return group_bound_[group]; }
  // Weight of q's entry i in the planning metric: its group's bound, 0 for a locked DOF.
  const VecQ& weights() const { return weights_; }

  // Upper bound of the displacement of any backbone point along the straight line from qa to
  // qb: sum over groups of bound * |dq_group| [m].
  double MotionBound(const VecQ& qa, const VecQ& qb) const;
  // q with every free DOF clamped into its bounds (locked DOFs untouched).
  void Clamp(VecQ* q) const;
  bool Contains(const VecQ& q) const;
  // The reference q whose locked DOFs every planned q keeps.
  const VecQ& reference() const { return reference_; }

 private:
  int dof_ = 0;
  int num_free_ = 0;
  std::array<int, kMaxDof> free_{};
  std::array<int, kMaxDof> group_of_{};  // group of q's entry i
  std::array<double, kMaxDof> lower_{};
  std::array<double, kMaxDof> upper_{};
  std::array<double, kMaxGroups> group_bound_{};
  int num_groups_ = 0;
  VecQ weights_;
  VecQ reference_;
};

}  // namespace tendril
