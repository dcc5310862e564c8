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

void AddSceneWorkspaceField(const PlannerParams& params, const GeometryScene& scene, const Vec3& x,
                            SceneQueryScratch* scratch, double* potential, Vec3* velocity) {
  const int n =
      scene.QueryArc(PointArc(x, 0), params.rho0, &scratch->geometry, scratch->hits, kMaxSceneHits);
  for (int h = 0; h < n; ++h) {
    const GeometryHit& hit = scratch->hits[h];
    if (!(hit.distance < params.rho0)) continue;
    const double rho = std::max(hit.distance, params.rho_floor);
    *potential += 0.5 * params.eta * std::pow(1 / rho - 1 / params.rho0, 2);
    *velocity += Repulsion(params, hit.distance, hit.normal);
  }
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

}  // namespace tendril
