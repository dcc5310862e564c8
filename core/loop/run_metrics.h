// Outcome measures of a run (docs/CONVENTIONS.md, Command line): clearance (spheres: over the
// densely sampled body; every other kind: the exact distance of the GeometryScene,
// docs/ARCHITECTURE.md, Distances), tip error, tendon strain, smoothness, base travel and cycle
// times.
#pragma once

#include <vector>

#include "core/loop/cycle_time_histogram.h"
#include "core/model/kinematics.h"
#include "core/model/robot_model.h"
#include "core/planner/planner.h"

namespace tendril {
class TrueBody;  // core/loop/realistic_plant.h
}

namespace tendril {

inline constexpr int kClearanceSamplesPerSegment = 40;

// Smallest distance between the arm's body and an obstacle, over the backbone sampled densely.
struct BodyDistance {
  double surface = 0;   // body surface to obstacle surface [m] (< 0: contact)
  double backbone = 0;  // backbone to obstacle surface [m]
};
BodyDistance BodyObstacleDistance(const RobotModel& model, const KinematicsWorkspace& kin,
                                  const Obstacle& obstacle);
// The same over a plant's true backbone (RealisticPlant::body()).
BodyDistance BodyObstacleDistance(const RobotModel& model, const TrueBody& body,
                                  const Obstacle& obstacle);

// Largest |l - L| / (zeta L) over all tendons of q (> 1 is beyond the limit).
double MaxTendonStrain(const RobotModel& model, const VecQ& q);

// Order statistics of `samples_us` (reorders it).
CycleTimeStats SummarizeCycleTimes(std::vector<double>* samples_us);

class RunMetrics {
 public:
  explicit RunMetrics(const RobotModel& model) : model_(model) {}
  // Accounts one cycle after the plant moved; `q` is the new state, `kin` its kinematics. With
  // `truth` (a plant that is not the model), clearance, contacts and the tip error are measured
  // on the true body and its tip instead of `kin` and `tip`. The obstacles of `scene` (optional,
  // with its scratch) count toward the clearance too.
  void Add(const VecQ& q, const KinematicsWorkspace& kin, const Vec3& tip, const Vec3& target,
           const Obstacle* obstacles, int num_obstacles, double dt, double cycle_us,
           const TrueBody* truth = nullptr, const GeometryScene* scene = nullptr,
           SceneQueryScratch* scratch = nullptr);

  long long cycles = 0;
  // Until a distance was measured (no obstacle, or only empty point sets), both are
  // kNotMeasured and HasClearance() is false: report "n/a" or null, never the number.
  static constexpr double kNotMeasured = 1e9;
  double min_clearance = kNotMeasured;
  double min_backbone_distance = kNotMeasured;
  bool HasClearance() const { return min_clearance < kNotMeasured; }
  long long collisions = 0;        // contact events (entering contact)
  long long collision_cycles = 0;  // cycles in contact
  double final_tip_error = 0;
  double max_tip_error = 0;
  double max_strain = 0;
  long long limit_violations = 0;  // cycles with any tendon at or beyond (1 +- zeta) L
  double base_travel = 0;
  double TendonJerkRms() const;
  CycleTimeStats CycleTimes() const { return cycle_us_.Summary(); }

 private:
  // Lowers the clearances by sphere b if it can; true if the body touches it.
  bool AddSphere(const KinematicsWorkspace& kin, const Obstacle& ob);
  // The same for the scene's obstacles.
  bool AddScene(const KinematicsWorkspace& kin, const GeometryScene& scene,
                SceneQueryScratch* scratch);
  // The scene against the true body, sampled as BodyObstacleDistance samples it.
  bool AddSceneTrue(const TrueBody& truth, const GeometryScene& scene, SceneQueryScratch* scratch);

  const RobotModel& model_;
  bool in_contact_ = false;
  VecQ prev_q_, prev_v_, prev_a_;
  int history_ = 0;
  double jerk_sq_ = 0;
  long long jerk_n_ = 0;
  CycleTimeHistogram cycle_us_;       // constant memory, whatever the run's length
  ArcMemo scene_memo_[kMaxSegments];  // what each segment's last scene query learnt
};

}  // namespace tendril
