#include "core/planner/scene_repulsion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/arc.h"
#include "core/planner/psp_terms.h"

namespace tendril {

int AddSceneRepulsionAtPsp(const PlannerParams& params, const PlannerInput& in, double body,
                           double cutoff, PspDiagnostics* d, int* penetrating) {
  if (!in.scene) return 0;
  SceneQueryScratch& s = *in.scene_scratch;
  // The PSP's memo slot: by segment and xi (any slot would be correct; these rarely collide).
  constexpr int kSlots = GeometryScratch::kPspSlotsPerSegment;
  const int slot = d->segment * kSlots +
                   std::clamp(static_cast<int>(std::lround(d->xi * (kSlots - 1))), 0, kSlots - 1);
  const int n =
      in.scene->QueryArcCoherent(PointArc(d->position, body), cutoff, kCoherenceMargin, &s.geometry,
                                 s.hits, kMaxSceneHits, &s.geometry.psp_memo[slot]);
  for (int h = 0; h < n; ++h) {
    const double rho = s.hits[h].distance;
    d->min_rho = std::min(d->min_rho, rho);
    if (rho <= 0) ++*penetrating;
    if (rho < params.rho0) {
      d->v_rep += Repulsion(params, rho, s.hits[h].normal);
      ++d->active;
    }
  }
  return n;
}

double SceneSlowdownAtPsp(const PlannerParams& params, const PlannerInput& in, int num_hits,
                          const Vec3& v_a) {
  double f = 1;
  for (int h = 0; h < num_hits; ++h) {
    const GeometryHit& hit = in.scene_scratch->hits[h];
    if (hit.distance >= params.slowdown_clearance) continue;
    f = std::min(f, SlowdownFactor(params, hit.distance, hit.normal, v_a));
  }
  return f;
}

bool NearestSceneHit(const GeometryScene& scene, const Arc& arc, double cutoff,
                     SceneQueryScratch* scratch, GeometryHit* nearest) {
  for (;;) {
    const int n = scene.QueryArc(arc, cutoff, &scratch->geometry, scratch->hits, kMaxSceneHits);
    int best = -1;
    for (int h = 0; h < n; ++h) {
      if (best < 0 || scratch->hits[h].distance < scratch->hits[best].distance) best = h;
    }
    if (best < 0) return false;
    // All obstacles below the cutoff were reported: the best of them is the nearest.
    if (n < kMaxSceneHits || !(scratch->hits[best].distance < cutoff)) {
      *nearest = scratch->hits[best];
      return true;
    }
    cutoff = scratch->hits[best].distance + 1e-12;  // some were dropped: ask again, tighter
  }
}

bool NearestSceneHitCoherent(const GeometryScene& scene, const Arc& arc, double cutoff,
                             double margin, SceneQueryScratch* scratch, ArcMemo* memo,
                             GeometryHit* nearest) {
  if (scene.ProbeClear(arc, cutoff, margin, &scratch->geometry, memo)) return false;
  if (!NearestSceneHit(scene, arc, cutoff, scratch, nearest)) {
    scene.Remember(arc, cutoff - kMemoSlack, std::numeric_limits<double>::infinity(), memo);
    return false;
  }
  scene.Remember(arc, nearest->distance - kMemoSlack, nearest->distance, memo);
  return true;
}

namespace {

// One closest point (hit on segment s) acting: repulsion, slowdown, diagnostics.
void ActAtClosestPoint(const RobotModel& model, const PlannerParams& params,
                       const KinematicsWorkspace& kin, int s, const GeometryHit& hit,
                       const SceneClosestSums& sums, PlannerOutput* out) {
  const double rho = hit.distance;
  const bool repel = rho < params.rho0;
  const Vec3 v_rep = repel ? Repulsion(params, rho, hit.normal) : Vec3::Zero();
  PointJacobian(model, kin, s, hit.xi, nullptr, sums.J);
  ZeroLockedColumns(model, sums.J);
  double damping = 0;
  if (repel) {
    damping = PseudoInverseApply(*sums.J, v_rep, params, sums.tmp, nullptr, kBaseDof + 3 * (s + 1));
    *sums.q_rep += *sums.tmp;
  }
  if (params.slowdown_clearance > 0 && rho < params.slowdown_clearance) {
    const Vec3 v_a = *sums.J * *sums.q_att;
    *sums.slowdown = std::min(*sums.slowdown, SlowdownFactor(params, rho, hit.normal, v_a));
  }
  out->min_rho = std::min(out->min_rho, rho);
  if (rho <= 0) ++out->penetrating;
  if (!repel) return;
  RecordClosestPsp(s, hit.xi, hit.backbone_point, rho, v_rep, damping, out);
}

}  // namespace

void AddSceneClosestPsps(const RobotModel& model, const PlannerParams& params,
                         const PlannerInput& in, const KinematicsWorkspace& kin, int per_segment,
                         bool surface, double reach, const SceneClosestSums& sums,
                         PlannerOutput* out) {
  if (!in.scene) return;
  SceneQueryScratch& scratch = *in.scene_scratch;
  const int m = per_segment;
  for (int s = 0; s < model.num_segments(); ++s) {
    const double body = surface ? model.segments[s].body_radius : 0.0;
    const Arc arc = SegmentArc(kin, s, body);
    const int n =
        in.scene->QueryArcCoherent(arc, reach, kCoherenceMargin, &scratch.geometry, scratch.hits,
                                   kMaxSceneHits, &scratch.geometry.segment_memo[s]);
    for (int h = 0; h < n; ++h) {
      const GeometryHit& hit = scratch.hits[h];
      // Skip points that coincide with a fixed PSP (or the previous segment's tip).
      const double km = hit.xi * m;
      if (std::abs(km - std::round(km)) < 1e-6 && (km > 0.5 || s > 0)) continue;
      ActAtClosestPoint(model, params, kin, s, hit, sums, out);
    }
  }
}

}  // namespace tendril
