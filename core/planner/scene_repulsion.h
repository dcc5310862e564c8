// The planner's terms from the obstacles of a GeometryScene (docs/ARCHITECTURE.md, Distances):
// the exact body-to-obstacle distances of every non-sphere kind repel the fixed PSPs (eq. 8) and
// slow the arm, exactly as a sphere's would (their closest-point PSPs: closest_psps.h). Called
// from PlanStep; allocation-free (the hits go into the input's SceneQueryScratch).
#pragma once

#include "core/geometry/arc.h"
#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"

namespace tendril {

// The scene's obstacles within `cutoff` of the PSP d (at d->position, body radius `body`):
// adds their repulsion to d->v_rep and d->active, lowers d->min_rho and counts penetrations.
// Returns how many hits it left in in.scene_scratch->hits (0 without a scene).
int AddSceneRepulsionAtPsp(const PlannerParams& params, const PlannerInput& in, double body,
                           double cutoff, PspDiagnostics* d, int* penetrating);
// The smallest slowdown factor of the PSP's last `num_hits` hits for its attractive velocity v_a.
double SceneSlowdownAtPsp(const PlannerParams& params, const PlannerInput& in, int num_hits,
                          const Vec3& v_a);

// The scene obstacles' part of the workspace field at point x, as WorkspacePotential and
// WorkspaceVelocity (planner.h) give the spheres': every obstacle whose surface is within rho0
// of x adds eq. 8's potential 0.5 eta (1/rho - 1/rho0)^2 (rho floored) to *potential and its
// repulsive velocity to *velocity (the nearest kMaxSceneHits of them). For drawing (the field
// slice), outside the cycle.
void AddSceneWorkspaceField(const PlannerParams& params, const GeometryScene& scene, const Vec3& x,
                            SceneQueryScratch* scratch, double* potential, Vec3* velocity);

// The nearest scene obstacle to the tube `arc` if its surface distance is below `cutoff`: its
// hit into *nearest, true if found. Overflowing hits make the nearest one found bound a tighter
// query, so the result is the minimum over every obstacle. Allocation-free.
bool NearestSceneHit(const GeometryScene& scene, const Arc& arc, double cutoff,
                     SceneQueryScratch* scratch, GeometryHit* nearest);

// NearestSceneHit without a search when `memo` proves the tube clear of cutoff
// (GeometryScene::QueryArcCoherent); the same result. Renews *memo: on a miss from a second
// query up to cutoff + margin.
bool NearestSceneHitCoherent(const GeometryScene& scene, const Arc& arc, double cutoff,
                             double margin, SceneQueryScratch* scratch, ArcMemo* memo,
                             GeometryHit* nearest);

// How far beyond its cutoff a query that found nothing looks, so that the cycles after it can
// skip theirs while the body moves less than what it found [m] (docs/ARCHITECTURE.md,
// Distances: coherence).
inline constexpr double kCoherenceMargin = 0.002;

}  // namespace tendril
