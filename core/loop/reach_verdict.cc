#include "core/loop/reach_verdict.h"

#include <cstdio>

#include "core/loop/run_metrics.h"
#include "core/model/kinematics.h"
#include "core/planner/psp_terms.h"

namespace tendril {
namespace {

// The likely reason a static target was missed, from the run's end state, into reason[n].
void MissReason(const Simulation& sim, char* reason, size_t n) {
  const RobotModel& robot = sim.robot();
  const VecQ& q = sim.reading().q;
  const bool base_fixed = robot.base_locked[0] && robot.base_locked[1] && robot.base_locked[2];
  const double from_base = (sim.target() - Vec3(q[0], q[1], q[2])).norm();
  if (base_fixed && from_base > ArmReach(robot)) {
    std::snprintf(reason, n,
                  "out of reach: the target is %.1f mm from the fixed base, the arm %.1f mm "
                  "long at most",
                  1e3 * from_base, 1e3 * ArmReach(robot));
    return;
  }
  if (sim.params().guide == GuideMode::kGlobal && !sim.guide_path()) {
    for (auto it = sim.guide_events().rbegin(); it != sim.guide_events().rend(); ++it) {
      if (it->kind == "no-path") {
        std::snprintf(reason, n, "no path: %s", it->detail.c_str());
        return;
      }
    }
  }
  const PlannerOutput& out = sim.planner_output();
  if (out.active_repulsions > 0 || sim.metrics().collision_cycles > 0) {
    std::snprintf(reason, n, "obstacle: %d repulsions hold the body off at the end%s",
                  out.active_repulsions,
                  sim.planner_memory().local_minimum ? " (a local minimum)" : "");
    return;
  }
  // Eq. 15's equilibrium: the limit field's tip velocity J_e qdot_lim balances the attraction.
  Jac3 Je;
  PointJacobian(robot, sim.kinematics(), robot.num_segments() - 1, 1.0, nullptr, &Je);
  ZeroLockedColumns(robot, &Je);
  const double field_tip_speed = (Je * out.qdot_limit).norm();
  if (field_tip_speed >= 0.5 * out.v_att.norm() && out.v_att.norm() > 0) {
    std::snprintf(reason, n,
                  "limit field: its pull on the tip balances the attraction (eq. 15's "
                  "equilibrium; the planner's preset arm, or limit_nullspace_below: 0.8 and "
                  "mu: 0.25, reach it)");
    return;
  }
  const double strain = MaxTendonStrain(robot, q);
  if (strain >= 0.8) {
    std::snprintf(reason, n,
                  "limit field: a tendon is at %.0f %% of its strain limit and the field holds "
                  "the tip off (planner preset arm, or limit_nullspace_below and a small mu)",
                  100 * strain);
    return;
  }
  std::snprintf(reason, n,
                "not settled: still %.1f mm off when the run ended (a longer sim.duration, or a "
                "larger planner k)",
                1e3 * sim.metrics().final_tip_error);
}

}  // namespace

double ArmReach(const RobotModel& robot) {
  double reach = 0;
  for (const SegmentSpec& s : robot.segments) reach += (1 + s.max_strain) * s.normal_length;
  return reach;
}

ReachVerdict JudgeReach(const Simulation& sim) {
  ReachVerdict v;
  const Scenario& sc = sim.scenario();
  v.tolerance = sc.sim.reach_tolerance;
  v.error = sim.metrics().final_tip_error;
  const double t = sim.time();
  v.judged = (sc.target.At(t) - sc.target.At(t - sc.sim.dt)).norm() == 0;
  if (!v.judged) return v;
  v.reached = v.error <= v.tolerance;
  if (!v.reached) MissReason(sim, v.reason, sizeof v.reason);
  return v;
}

}  // namespace tendril
