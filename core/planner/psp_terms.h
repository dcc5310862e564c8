// The per-point terms of the planner that the sphere and the scene obstacles share
// (docs/CONVENTIONS.md, Planner): the repulsion of eq. 8, the slowdown factor and the base
// columns a locked base removes.
#pragma once

#include <algorithm>

#include "core/model/robot_model.h"
#include "core/planner/planner.h"
#include "core/planner/planner_params.h"

namespace tendril {

// Repulsive velocity of eq. 8 for distance rho (floored) along unit direction n.
inline Vec3 Repulsion(const PlannerParams& p, double rho, const Vec3& n) {
  const double r = std::max(rho, p.rho_floor);
  return p.eta * (1.0 / r - 1.0 / p.rho0) / (r * r) * n;
}

// Distance of x from sphere b's surface less `body_radius`, and in *n the unit direction from
// its centre to x (+z at the centre).
inline double SphereDistance(const Vec3& x, const Obstacle& b, double body_radius, Vec3* n) {
  const Vec3 d = x - b.center;
  const double len = d.norm();
  *n = len > 0 ? Vec3(d / len) : Vec3::UnitZ();
  return len - b.radius - body_radius;
}

inline void ZeroLockedColumns(const RobotModel& model, Jac3* J) {
  for (int i = 0; i < kBaseDof; ++i) {
    if (model.base_locked[i]) J->col(i).setZero();
  }
}

// Counts one closest-point PSP that acted this cycle and keeps its diagnostics while there is
// room (kMaxClosestDiagnostics); the sphere and the scene paths both report through it.
inline void RecordClosestPsp(int segment, double xi, const Vec3& position, double rho,
                             const Vec3& v_rep, double damping, PlannerOutput* out) {
  ++out->active_repulsions;
  if (out->num_closest_diag < kMaxClosestDiagnostics) {
    PspDiagnostics& d = out->closest_psps[out->num_closest_diag++];
    d.segment = segment;
    d.xi = xi;
    d.position = position;
    d.min_rho = rho;
    d.active = 1;
    d.v_rep = v_rep;
    d.damping = damping;
  }
  ++out->num_closest_psps;
}

// Slowdown factor of one (point, obstacle) pair: the attractive velocity of the point v_a
// approaching the obstacle (outward normal n) at surface clearance rho. Linear in clearance
// from min_scale at contact to 1 at `clearance`, weighted by the cosine of the approach angle,
// so motion tangential to or away from the obstacle is not slowed.
inline double SlowdownFactor(const PlannerParams& p, double rho, const Vec3& n, const Vec3& v_a) {
  const double speed = v_a.norm();
  if (speed <= 0 || rho >= p.slowdown_clearance) return 1;
  const double approach = -n.dot(v_a) / speed;
  if (approach <= 0) return 1;
  const double lin = std::clamp(rho / p.slowdown_clearance, 0.0, 1.0);
  const double scale = p.slowdown_min_scale + (1 - p.slowdown_min_scale) * lin;
  return 1 - (1 - scale) * approach;
}

}  // namespace tendril
