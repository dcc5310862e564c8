// Local-minimum detection and escape for the potential-field planner: the tip error
// stops decreasing while a repulsion balances the attraction. With escape: circulate, a bounded
// velocity tangential to the obstacle's surface slides the blocked part of the arm around it,
// after the magnetic-field-inspired navigation of Ataka et al.: at the arm's point closest to
// the blocking obstacle, v = B x n, with n the obstacle's outward normal there and the field
// direction B fixed when the escape starts (n x the direction the attraction pulls the point),
// so the point orbits the obstacle toward the target side instead of dithering. Every obstacle
// kind: the spheres in closed form, the others (boxes, capsules, meshes, point sets) by the
// GeometryScene's closest pair, whose normal points from the obstacle's closest surface point to
// the arm (docs/CONVENTIONS.md, Planner: Local minimum).
#pragma once

#include "core/model/kinematics.h"
#include "core/planner/planner.h"

namespace tendril {

struct EscapeInput {
  Vec3 tip = Vec3::Zero();     // x_e, world frame [m]
  Vec3 target = Vec3::Zero();  // x_d [m]
  double tip_speed = 0;        // commanded tip speed without the escape term [m/s]
  bool repulsion_active = false;
  int num_obstacles = 0;        // spheres
  int num_scene_obstacles = 0;  // obstacles of the other kinds
  double dt = 0.001;
};

struct EscapeState {
  bool local_minimum = false;
  bool start = false;     // an escape should start this cycle (call StartEscape)
  bool escaping = false;  // an escape is in progress
};

// Finds the escape's obstacle among this cycle's spheres or scene obstacles of `in` by its id
// (an obstacle deleted or added before it moves its index); one that is gone is marked so that
// UpdateEscape ends the escape. Call before UpdateEscape.
void FindEscapeObstacle(const PlannerInput& in, PlannerMemory* memory);

// Advances the detector by one cycle; ends a finished escape.
EscapeState UpdateEscape(const PlannerParams& params, const EscapeInput& in, PlannerMemory* memory);

// Picks the blocking (segment, obstacle) pair over every kind, the one with the smallest surface
// distance (a sphere on a tie), remembers its obstacle by id and fixes the field direction B from
// the attractive actuator velocity q_att.
void StartEscape(const RobotModel& model, const KinematicsWorkspace& kin, const PlannerInput& in,
                 const VecQ& q_att, PlannerMemory* memory);

// The circulation velocity (|v| = escape_speed) and where it acts: the point of the escape's
// segment closest to its obstacle, and the obstacle's outward normal there. Ends the escape, and
// returns false, once that point is beyond rho0 of the obstacle (it is free), once the obstacle
// has moved on, or if no escape is in progress.
bool EscapeVelocity(const PlannerParams& params, const RobotModel& model,
                    const KinematicsWorkspace& kin, const PlannerInput& in, PlannerMemory* memory,
                    int* segment, double* xi, Vec3* velocity, Vec3* normal);

}  // namespace tendril
