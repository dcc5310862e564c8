#include "core/planner/local_minimum.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/arc.h"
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

// How far out the blocking pair is looked for among the scene's obstacles when there is no
// sphere nearer [m]: any obstacle of the workspace.
constexpr double kEscapeSearchCutoff = 1e9;

// How far scene obstacle `id` has moved since it was at `before` (world box `box_before`) [m]:
// the bound of the displacement of a rigid shape; for a point set, whose points change freely,
// the displacement of its world box's corners.
double SceneObstacleMotion(const GeometryScene& scene, int id, const ObstaclePlacement& before,
                           const Aabb& box_before) {
  if (scene.kind(id) != ShapeKind::kPointSet) return scene.Displacement(id, before);
  const Aabb& box = scene.box(id);
  return std::max((box.lo - box_before.lo).norm(), (box.hi - box_before.hi).norm());
}

}  // namespace

void FindEscapeObstacle(const PlannerInput& in, PlannerMemory* m) {
  const int i = m->escape_obstacle;
  if (i < 0) return;
  const bool scene = m->escape_in_scene;
  const int n = scene ? (in.scene ? in.scene->size() : 0) : in.num_obstacles;
  const int* scene_ids = in.scene_ids;
  // The id of obstacle b of the escape's kind; -1 if it has none.
  auto id_of = [&](int b) {
    if (!scene) return in.obstacles[b].id;
    return scene_ids ? scene_ids[b] : -1;
  };
  if (i < n && id_of(i) == m->escape_id) return;  // where it was
  // Moved, or gone (an index past the obstacles, which ends the escape). Obstacles without ids
  // are known by their place only.
  m->escape_obstacle = n;
  for (int b = 0; b < n && m->escape_id >= 0; ++b) {
    if (id_of(b) == m->escape_id) m->escape_obstacle = b;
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
        if (p.escape == EscapeMode::kCirculate && in.num_obstacles + in.num_scene_obstacles > 0) {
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
    const bool gone =
        m->escape_obstacle >= (m->escape_in_scene ? in.num_scene_obstacles : in.num_obstacles);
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

void StartEscape(const RobotModel& model, const KinematicsWorkspace& kin, const PlannerInput& in,
                 const VecQ& q_att, PlannerMemory* m) {
  // The blocking pair: smallest surface distance over segments and obstacles of every kind,
  // the spheres first (a scene obstacle must be strictly nearer).
  double best = std::numeric_limits<double>::infinity();
  double xi = 0;
  Vec3 n = Vec3::Zero();
  for (int s = 0; s < model.num_segments(); ++s) {
    for (int b = 0; b < in.num_obstacles; ++b) {
      const ArcClosestPoint cp = ClosestPointOnSegment(kin, s, in.obstacles[b].center);
      const double d = cp.distance - in.obstacles[b].radius - model.segments[s].body_radius;
      if (d < best) {
        best = d;
        xi = cp.xi;
        n = (cp.position - in.obstacles[b].center).normalized();
        m->escape_segment = s;
        m->escape_obstacle = b;
        m->escape_id = in.obstacles[b].id;
        m->escape_in_scene = false;
      }
    }
  }
  if (in.scene && in.scene_scratch) {
    GeometryScratch* scratch = &in.scene_scratch->geometry;
    for (int s = 0; s < model.num_segments(); ++s) {
      GeometryHit hit;
      const Arc arc = SegmentArc(kin, s, model.segments[s].body_radius);
      const double cutoff = std::isfinite(best) ? best : kEscapeSearchCutoff;
      if (!in.scene->NearestObstacle(arc, cutoff, scratch, &hit) || !(hit.distance < best)) {
        continue;
      }
      best = hit.distance;
      xi = hit.xi;
      n = hit.normal;
      m->escape_segment = s;
      m->escape_obstacle = hit.obstacle;
      m->escape_id = in.scene_ids ? in.scene_ids[hit.obstacle] : -1;
      m->escape_in_scene = true;
    }
  }
  if (m->escape_obstacle < 0) return;
  if (m->escape_in_scene) {
    m->escape_placement = in.scene->Placement(m->escape_obstacle);
    m->escape_box = in.scene->box(m->escape_obstacle);
  } else {
    m->escape_center = in.obstacles[m->escape_obstacle].center;
  }
  // B = n x g, g the attraction's pull on that point. When g is (nearly) along -n, every
  // tangent is as short a way round; take the one sideways to the backbone (normal to both n
  // and the backbone tangent), which no repulsion in the plane of the arm opposes.
  Jac3 J;
  PointJacobian(model, kin, m->escape_segment, xi, nullptr, &J);
  const Vec3 g = J * q_att;
  const Vec3 gt = g - g.dot(n) * n;
  Vec3 t;
  if (gt.norm() > 0.2 * g.norm() && g.norm() > 0) {
    t = gt.normalized();
  } else {
    const Vec3 axis = PointFrame(kin, m->escape_segment, xi).linear().col(2);
    t = TangentNear(n, n.cross(axis));
  }
  m->escape_axis = n.cross(t).normalized();
}

bool EscapeVelocity(const PlannerParams& p, const RobotModel& model, const KinematicsWorkspace& kin,
                    const PlannerInput& in, PlannerMemory* m, int* segment, double* xi,
                    Vec3* velocity, Vec3* normal) {
  if (m->escape_obstacle < 0) return false;
  const int s = m->escape_segment;
  const double body = model.segments[s].body_radius;
  // The escape's point: the closest of its segment to its obstacle, with the outward normal
  // there, its clearance, and how far the obstacle has moved since the escape started.
  double clearance = 0, moved = 0;
  Vec3 n = Vec3::Zero();
  if (m->escape_in_scene) {
    GeometryHit hit;
    const int id = m->escape_obstacle;
    if (!in.scene->ArcObstacleDistance(SegmentArc(kin, s, body), id, p.rho0,
                                       &in.scene_scratch->geometry, &hit)) {
      clearance = p.rho0;  // nothing within rho0: free
    } else {
      clearance = hit.distance;
      n = hit.normal;
      *xi = hit.xi;
    }
    moved = SceneObstacleMotion(*in.scene, id, m->escape_placement, m->escape_box);
  } else {
    const Obstacle& ob = in.obstacles[m->escape_obstacle];
    const ArcClosestPoint cp = ClosestPointOnSegment(kin, s, ob.center);
    clearance = cp.distance - ob.radius - body;
    moved = (ob.center - m->escape_center).norm();
    n = (cp.position - ob.center).normalized();
    *xi = cp.xi;
  }
  // The point has come free, or the obstacle has moved on since the escape started (the
  // minimum moved with it; circulating around it would only drag the arm along).
  if (clearance >= p.rho0 || moved > 0.25 * p.rho0) {
    m->escape_obstacle = -1;
    m->local_minimum = false;
    ResetWindow(-1, m);
    return false;
  }
  const Vec3 t = m->escape_axis.cross(n);
  *segment = s;
  *normal = n;
  *velocity = t.norm() > 1e-9 ? Vec3(p.escape_speed * t.normalized()) : Vec3::Zero();
  return true;
}

}  // namespace tendril
