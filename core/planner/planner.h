// The real-time planner of Ataka et al. (docs/CONVENTIONS.md, Planner, paper eqs. 7-15) and two
// baselines.
//
// PlanStep is a pure function of (model, params, state, world) that writes into a workspace
// preallocated for the model and an obstacle capacity; it never allocates.
#pragma once

#include <array>
#include <vector>

#include "core/geometry/geometry_scene.h"
#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/planner/guided_attraction.h"
#include "core/planner/planner_params.h"

namespace tendril {

// A spherical obstacle (the planning proxy of any obstacle).
struct Obstacle {
  Vec3 center = Vec3::Zero();  // world frame [m]
  double radius = 0.01;        // [m]
  // The world obstacle's stable id (docs/ARCHITECTURE.md, The obstacle table); -1: none given,
  // the obstacle is known by its place in the array only.
  int id = -1;
};

// What a cycle's exact queries against a GeometryScene use (docs/ARCHITECTURE.md, Distances):
// the geometry scratch and room for the hits of one query. One per planning loop.
inline constexpr int kMaxSceneHits = 64;
struct SceneQueryScratch {
  GeometryScratch geometry;
  GeometryHit hits[kMaxSceneHits];
};

struct PlannerInput {
  const VecQ* q = nullptr;  // actuator state (size model.dof())
  Vec3 tip_measured;        // x_e, world frame [m]
  Vec3 target;              // x_d, world frame [m]
  const Obstacle* obstacles = nullptr;
  int num_obstacles = 0;
  // Obstacles of every other kind (optional): exact distances to them repel the fixed and the
  // closest-point PSPs, slow the arm and are circulated by the escape like the spheres
  // (docs/ARCHITECTURE.md, Distances). They take no part in `rho`. Both or neither.
  const GeometryScene* scene = nullptr;
  SceneQueryScratch* scene_scratch = nullptr;
  // The stable id of each scene obstacle (scene->size() of them; null: they are known by their
  // place in the scene only), so that the escape finds its obstacle after an edit.
  const int* scene_ids = nullptr;
  double dt = 0.001;  // cycle period; makes the stiff limit field exact over a cycle
  // With params.guide global: the guide's carrot the attraction follows (null: eq. 7's).
  const GuideCarrot* guide = nullptr;
};

inline constexpr int kMaxFixedPsps = kMaxSegments * 10;
// Closest-point PSPs (psp_mode: closest) whose diagnostics are kept; all of them act.
inline constexpr int kMaxClosestDiagnostics = 32;

// Diagnostics of one point subjected to potential.
struct PspDiagnostics {
  int segment = 0;
  double xi = 0;
  Vec3 position = Vec3::Zero();
  double min_rho = 0;         // smallest rho to any obstacle [m] (inf if none)
  int active = 0;             // obstacles within rho0
  Vec3 v_rep = Vec3::Zero();  // summed repulsive workspace velocity [m/s]
  double damping = 0;         // damping used in its pseudo-inverse
};

struct PlannerOutput {
  VecQ qdot;                  // actuator velocity (eq. 15) [m/s, rad/s]
  VecQ qdot_limit;            // w * mechanical-limit term, tendon entries only
  Vec3 v_att = Vec3::Zero();  // attractive tip velocity (eq. 7)
  double w = 0;               // weight w(x) (eq. 13)
  double tip_damping = 0;     // damping used for J_e^+
  double tip_condition = 0;   // condition number of J_e J_e^T
  int num_psps = 0;
  std::array<PspDiagnostics, kMaxFixedPsps> psps;
  // psp_mode closest: the closest backbone point of each segment to each obstacle in reach.
  int num_closest_psps = 0;  // all that acted this cycle
  int num_closest_diag = 0;  // min(num_closest_psps, kMaxClosestDiagnostics)
  std::array<PspDiagnostics, kMaxClosestDiagnostics> closest_psps;
  double slowdown_scale = 1;     // factor applied to the attractive velocity (1 = none)
  bool local_minimum = false;    // a local minimum is detected (and not yet escaped)
  bool escaping = false;         // the circulation velocity is active
  Vec3 v_escape = Vec3::Zero();  // circulation velocity of the blocked point [m/s]
  int active_repulsions = 0;     // (PSP, obstacle) pairs within rho0 (scene ones included)
  int penetrating = 0;           // pairs with rho <= 0 (collisions at PSPs)
  double min_rho = 0;            // over all pairs [m]
  int num_obstacles = 0;
  bool valid = false;  // false if the result was not finite (qdot is zeroed)
};

// The sphere obstacles that can matter to each segment in one cycle (docs/ARCHITECTURE.md,
// Distances: the sphere broad phase), found once per cycle by PlanStep and read by the
// fixed-PSP and the closest-point loops. Sized by PlannerWorkspace::Reserve.
struct SphereCandidates {
  // Segment s's near spheres (possibly within reach of it): near[s * capacity + k] for
  // k < near_count[s], increasing obstacle indices, with near_bound[...] =
  // SegmentDistanceBound(kin, s, centre) - radius [m].
  std::vector<int> near;
  std::vector<double> near_bound;
  std::array<int, kMaxSegments> near_count{};
  // Its far spheres (beyond reach, but one may be the nearest of a PSP with nothing in reach):
  // far[s * capacity + k] for k < far_count[s], increasing indices.
  std::vector<int> far;
  std::array<int, kMaxSegments> far_count{};
  // Each near sphere's smallest centre distance from the segment's base and its fixed PSPs,
  // once psps_measured[s] of them are in (bounds the closest-point search) [m].
  std::vector<double> near_point_distance;
  std::array<int, kMaxSegments> psps_measured{};
  bool broad_phase = true;  // as last found (false: the all-pairs reference)
  int capacity = 0;
  // One fixed PSP's rho to each near sphere of its segment (its slowdown reads them) [m].
  std::vector<double> psp_rho;
};

// Preallocated per-caller scratch (one per thread).
class PlannerWorkspace {
 public:
  PlannerWorkspace(const RobotModel& model, int max_obstacles);
  int max_obstacles() const { return max_obstacles_; }
  int dof() const { return dof_; }
  // Grows the obstacle capacity (allocates; call outside the real-time loop).
  void Reserve(int max_obstacles);

  KinematicsWorkspace kin;
  PlannerOutput out;
  SphereCandidates spheres;
  // false: every sphere is a candidate of every segment, so the loops visit every pair (the
  // reference the broad phase is tested against; the output is the same bit for bit).
  bool sphere_broad_phase = true;

 private:
  int dof_;
  int max_obstacles_;
};

// State that the local-minimum detection and the escape carry across cycles. The caller owns
// it (one per planning loop); PlanStep keeps no other state between calls.
struct PlannerMemory {
  double window_time = 0;          // time since the progress window started [s]
  double window_start_error = -1;  // tip error at its start (< 0: not started) [m]
  bool local_minimum = false;
  long long local_minimum_events = 0;  // rising edges of local_minimum
  // Circulation: the obstacle escaped from (its index in this cycle's spheres, or with
  // escape_in_scene in its scene, found again by its id each cycle, so that deleting an
  // earlier one does not change it) and the fixed field direction B around it.
  int escape_obstacle = -1;
  int escape_id = -1;
  bool escape_in_scene = false;
  int escape_segment = -1;
  Vec3 escape_axis = Vec3::Zero();
  Vec3 escape_center = Vec3::Zero();  // a sphere's centre when the escape started [m]
  // A scene obstacle's placement and world box when the escape started.
  ObstaclePlacement escape_placement;
  Aabb escape_box;
  double escape_time = 0;         // since the escape started [s]
  double escape_start_error = 0;  // tip error when it started [m]
  void Reset() { *this = PlannerMemory(); }
};

// One planning cycle. Requires ws built for `model` and input.num_obstacles <= capacity.
// `memory` (may be null: no detection, no escape) is read and updated.
void PlanStep(const RobotModel& model, const PlannerParams& params, const PlannerInput& input,
              PlannerWorkspace* ws, PlannerMemory* memory = nullptr);

// Damped least-squares pseudo-inverse times a workspace vector: J^T (J J^T + lambda^2 I)^-1 v.
// Writes the result (size J.cols()) to *out; returns the damping lambda used. If used_cols >= 0,
// the columns from used_cols on are known to be zero (a point's Jacobian has no column for the
// segments beyond its own) and are skipped.
double PseudoInverseApply(const Jac3& J, const Vec3& v, const PlannerParams& params, VecQ* out,
                          double* condition = nullptr, int used_cols = -1);

// The potential U(x) of the workspace fields at x for the renderer's field slice:
// attractive 0.5 k |x - x_d|^2 plus repulsive 0.5 eta (1/rho - 1/rho0)^2.
double WorkspacePotential(const PlannerParams& params, const Vec3& x, const Vec3& target,
                          const Obstacle* obstacles, int num_obstacles);
// Workspace velocity -grad U at x (the arrow field of the slice).
Vec3 WorkspaceVelocity(const PlannerParams& params, const Vec3& x, const Vec3& target,
                       const Obstacle* obstacles, int num_obstacles);

// Strain limit of segment i under params (zeta override or the robot's).
double StrainLimit(const RobotModel& model, const PlannerParams& params, int segment);

}  // namespace tendril
