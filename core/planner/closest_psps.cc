#include "core/planner/closest_psps.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/arc.h"
#include "core/model/closest_point.h"
#include "core/planner/psp_terms.h"
#include "core/planner/scene_repulsion.h"
#include "core/planner/sphere_candidates.h"

namespace tendril {
namespace {

// A point at xi of segment s that coincides with one of its `per_segment` fixed PSPs (or with
// the previous segment's tip, xi = 0) already acts as that PSP: it is skipped.
bool AtFixedPsp(int s, double xi, int per_segment) {
  const double km = xi * per_segment;
  return std::abs(km - std::round(km)) < 1e-6 && (km > 0.5 || s > 0);
}

// One closest point of segment s (at xi, backbone point `position`, clearance rho, unit normal
// away from the obstacle) acting: repulsion, slowdown, diagnostics.
void ActAtClosestPoint(const RobotModel& model, const PlannerParams& params,
                       const KinematicsWorkspace& kin, int s, double xi, const Vec3& position,
                       double rho, const Vec3& normal, const ClosestSums& sums,
                       PlannerOutput* out) {
  const bool repel = rho < params.rho0;
  const Vec3 v_rep = repel ? Repulsion(params, rho, normal) : Vec3::Zero();
  PointJacobian(model, kin, s, xi, nullptr, sums.J);
  ZeroLockedColumns(model, sums.J);
  double damping = 0;
  if (repel) {
    damping = PseudoInverseApply(*sums.J, v_rep, params, sums.tmp, nullptr, kBaseDof + 3 * (s + 1));
    *sums.q_rep += *sums.tmp;
  }
  if (params.slowdown_clearance > 0 && rho < params.slowdown_clearance) {
    const Vec3 v_a = *sums.J * *sums.q_att;
    *sums.slowdown = std::min(*sums.slowdown, SlowdownFactor(params, rho, normal, v_a));
  }
  out->min_rho = std::min(out->min_rho, rho);
  if (rho <= 0) ++out->penetrating;
  if (!repel) return;
  RecordClosestPsp(s, xi, position, rho, v_rep, damping, out);
}

// The spheres near segment s (its broad-phase candidates) whose closest point is within reach.
void SphereClosestPoints(const RobotModel& model, const PlannerParams& params,
                         const PlannerInput& in, const KinematicsWorkspace& kin,
                         const SphereCandidates& spheres, const ClosestReach& where, int s,
                         const ClosestSums& sums, PlannerOutput* out) {
  const int m = where.per_segment;
  const double body = where.surface ? model.segments[s].body_radius : 0.0;
  const size_t row = static_cast<size_t>(s) * spheres.capacity;
  // Every point of the arc is within half the PSP spacing (arc length, so also in space) of
  // the base or a fixed PSP: none is nearer to a centre than their smallest distance less that
  // (docs/ARCHITECTURE.md, Distances: the sphere broad phase).
  const bool points_bound = spheres.broad_phase && spheres.psps_measured[s] == m;
  const double half_spacing = 0.5 * kin.shape[s].s / m;
  for (int k = 0; k < spheres.near_count[s]; ++k) {
    // The bound is SegmentDistanceBound - radius, the same test as without the broad phase.
    if (spheres.near_bound[row + k] - body >= where.reach) continue;
    const Obstacle& ob = in.obstacles[spheres.near[row + k]];
    // No closest point within reach: the search would find rho >= reach and skip it.
    if (points_bound && spheres.near_point_distance[row + k] - half_spacing - ob.radius - body >=
                            where.reach + kSphereBoundSlack) {
      continue;
    }
    const ArcClosestPoint cp = ClosestPointOnSegment(kin, s, ob.center);
    const double rho = cp.distance - ob.radius - body;
    if (rho >= where.reach || AtFixedPsp(s, cp.xi, m)) continue;
    Vec3 nrm;
    SphereDistance(cp.position, ob, body, &nrm);
    ActAtClosestPoint(model, params, kin, s, cp.xi, cp.position, rho, nrm, sums, out);
  }
}

// The scene's obstacles within reach of segment s, each at its closest point.
void SceneClosestPoints(const RobotModel& model, const PlannerParams& params,
                        const PlannerInput& in, const KinematicsWorkspace& kin,
                        const ClosestReach& where, int s, const ClosestSums& sums,
                        PlannerOutput* out) {
  SceneQueryScratch& scratch = *in.scene_scratch;
  const double body = where.surface ? model.segments[s].body_radius : 0.0;
  const Arc arc = SegmentArc(kin, s, body);
  const int n =
      in.scene->QueryArcCoherent(arc, where.reach, kCoherenceMargin, &scratch.geometry,
                                 scratch.hits, kMaxSceneHits, &scratch.geometry.segment_memo[s]);
  for (int h = 0; h < n; ++h) {
    const GeometryHit& hit = scratch.hits[h];
    if (AtFixedPsp(s, hit.xi, where.per_segment)) continue;
    ActAtClosestPoint(model, params, kin, s, hit.xi, hit.backbone_point, hit.distance, hit.normal,
                      sums, out);
  }
}

}  // namespace

void AddClosestPsps(const RobotModel& model, const PlannerParams& params, const PlannerInput& in,
                    const KinematicsWorkspace& kin, const SphereCandidates& spheres,
                    const ClosestReach& where, const ClosestSums& sums, PlannerOutput* out) {
  for (int s = 0; s < model.num_segments(); ++s) {
    SphereClosestPoints(model, params, in, kin, spheres, where, s, sums, out);
  }
  if (!in.scene) return;
  for (int s = 0; s < model.num_segments(); ++s) {
    SceneClosestPoints(model, params, in, kin, where, s, sums, out);
  }
}

}  // namespace tendril
