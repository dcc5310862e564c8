#include "core/planner/local_minimum.h"

#include <cmath>
#include <limits>

#include "core/model/closest_point.h"

namespace tendril {
namespace {

void ResetWindow(double error, PlannerMemory* m) {
  m->window_start_error = error;
  m->window_time = 0;
}

// A unit vector normal to n, as close as possible to `preferred`; falls back to the vertical
// and then the x-axis projected normal to n.
Vec3 TangentNear(const Vec3& n, const Vec3& preferred) {
  for (const Vec3& v : {preferred, Vec3(Vec3::UnitZ()), Vec3(Vec3::UnitX())}) {
    const Vec3 t = v - v.dot(n) * n;
    if (t.norm() > 0.1 * std::max(v.norm(), 1e-12)) return t.normalized();
  }
  return Vec3::UnitY();
}

}  // namespace

void FindEscapeObstacle(const Obstacle* obstacles, int num_obstacles, PlannerMemory* m) {
  const int i = m->escape_obstacle;
  if (i < 0 || (i < num_obstacles && obstacles[i].id == m->escape_id)) return;  // where it was
  // Moved, or gone (an index past the obstacles, which ends the escape). Obstacles without ids
  // are known by their place only.
  m->escape_obstacle = num_obstacles;
  for (int b = 0; b < num_obstacles && m->escape_id >= 0; ++b) {
    if (obstacles[b].id == m->escape_id) m->escape_obstacle = b;
  }
}

EscapeState UpdateEscape(const PlannerParams& p, const EscapeInput& in, PlannerMemory* m) {
  const double err = (in.tip - in.target).norm();
  const bool stalled = in.repulsion_active && err > p.escape_goal_tolerance &&
                       in.tip_speed < p.escape_stall_ratio * p.k * err;
  EscapeState st;

  // 1. Detection: over a window of stalled cycles, the error fell by too little.
  if (!stalled || m->window_start_error < 0) {
    ResetWindow(err, m);
    if (!stalled && m->escape_obstacle < 0) m->local_minimum = false;
  } else {
    m->window_time += in.dt;
    if (m->window_time >= p.escape_window) {
      const double rate = (m->window_start_error - err) / m->window_time;
      // Stuck: neither approaching the target nor being pushed off it (a moving obstacle
      // carrying the arm is not a minimum of the field; repulsion handles it).
      if (std::abs(rate) < p.escape_progress && !m->local_minimum) {
        m->local_minimum = true;
        ++m->local_minimum_events;
        if (p.escape == EscapeMode::kCirculate && in.num_obstacles > 0) {
          st.start = true;
          m->escape_time = 0;
          m->escape_start_error = err;
        }
      }
      ResetWindow(err, m);
    }
  }

  // 2. An escape lasts until the tip error has dropped clearly below its value at the
  // detection (what blocks may be the body, so a clear line of sight does not end it), the
  // target is reached or the escape times out.
  if (m->escape_obstacle >= 0 || st.start) {
    m->escape_time += in.dt;
    const bool gone = m->escape_obstacle >= in.num_obstacles;
    const bool progressed = err < m->escape_start_error - 0.25 * p.rho0;
    if (!st.start && (gone || progressed || err <= p.escape_goal_tolerance ||
                      m->escape_time > p.escape_timeout)) {
      m->escape_obstacle = -1;
      m->local_minimum = false;
      ResetWindow(err, m);
    } else {
      st.escaping = true;
    }
  }
  st.local_minimum = m->local_minimum;
  return st;
}

void StartEscape(const RobotModel& model, const KinematicsWorkspace& kin, const Obstacle* obstacles,
                 int num_obstacles, const VecQ& q_att, PlannerMemory* m) {
  // The blocking pair: smallest surface distance over segments and obstacles.
  double best = std::numeric_limits<double>::infinity();
  ArcClosestPoint best_cp;
  for (int s = 0; s < model.num_segments(); ++s) {
    for (int b = 0; b < num_obstacles; ++b) {
      const ArcClosestPoint cp = ClosestPointOnSegment(kin, s, obstacles[b].center);
      const double d = cp.distance - obstacles[b].radius - model.segments[s].body_radius;
      if (d < best) {
        best = d;
        best_cp = cp;
        m->escape_segment = s;
        m->escape_obstacle = b;
        m->escape_id = obstacles[b].id;
      }
    }
  }
  if (m->escape_obstacle < 0) return;
  m->escape_center = obstacles[m->escape_obstacle].center;
  // B = n x g, g the attraction's pull on that point. When g is (nearly) along -n, every
  // tangent is as short a way round; take the one sideways to the backbone (normal to both n
  // and the backbone tangent), which no repulsion in the plane of the arm opposes.
  Jac3 J;
  PointJacobian(model, kin, m->escape_segment, best_cp.xi, nullptr, &J);
  const Vec3 g = J * q_att;
  const Vec3 n = (best_cp.position - obstacles[m->escape_obstacle].center).normalized();
  const Vec3 gt = g - g.dot(n) * n;
  Vec3 t;
  if (gt.norm() > 0.2 * g.norm() && g.norm() > 0) {
    t = gt.normalized();
  } else {
    const Vec3 axis = PointFrame(kin, m->escape_segment, best_cp.xi).linear().col(2);
    t = TangentNear(n, n.cross(axis));
  }
  m->escape_axis = n.cross(t).normalized();
}

bool EscapeVelocity(const PlannerParams& p, const RobotModel& model, const KinematicsWorkspace& kin,
                    const Obstacle* obstacles, PlannerMemory* m, int* segment, double* xi,
                    Vec3* velocity, Vec3* normal) {
  if (m->escape_obstacle < 0) return false;
  const Obstacle& ob = obstacles[m->escape_obstacle];
  const ArcClosestPoint cp = ClosestPointOnSegment(kin, m->escape_segment, ob.center);
  const double clearance = cp.distance - ob.radius - model.segments[m->escape_segment].body_radius;
  // The point has come free, or the obstacle has moved on since the escape started (the
  // minimum moved with it; circulating around it would only drag the arm along).
  if (clearance >= p.rho0 || (ob.center - m->escape_center).norm() > 0.25 * p.rho0) {
    m->escape_obstacle = -1;
    m->local_minimum = false;
    ResetWindow(-1, m);
    return false;
  }
  const Vec3 n = (cp.position - ob.center).normalized();
  const Vec3 t = m->escape_axis.cross(n);
  *segment = m->escape_segment;
  *xi = cp.xi;
  *normal = n;
  *velocity = t.norm() > 1e-9 ? Vec3(p.escape_speed * t.normalized()) : Vec3::Zero();
  return true;
}

}  // namespace tendril
