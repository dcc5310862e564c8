// The backbone observer (docs/USER_GUIDE.md, Homing and the backbone observer): an extended
// Kalman filter on the constant-curvature model (docs/CONVENTIONS.md, Kinematics) that estimates
// the tendon lengths the backbone really has (the effective actuator state the planner should use
// for its PSPs and Jacobians) from the encoders (motor-side lengths, every cycle) and the tracker's
// tip frames (position and coil axis, with their timestamps).
//
// Model: the tendon lengths the backbone has are m(q) + delta. m(q) is the robot file's plant
// model on the encoders' stream q (`plant_model`: the friction play band run on q, slack,
// stretch, and per segment the constant-curvature arc that matches the sagging segment's end
// frame, ModelEquivalentTendons with 4 integration steps per segment; m(q) = q for an ideal robot
// file). The state delta (3N numbers) is what that model misses: calibration errors of the play,
// EA, EI and mass, drift. It changes slowly against the motors, so it is a random walk whose
// variance grows with time (`offset_walk`) and with motor travel (`offset_per_motion`), bounded by
// `max_offset`. A frame stamped at t_f is compared with the model at the motor lengths the
// encoders had at t_f (interpolated from a ring of past cycles): latency compensation that is
// exact while delta is constant over the latency. Measurement: tip position (3) and the tip axis
// in the two directions normal to the predicted axis (2).
//
// Why an EKF and not a sliding-window fit: the offsets are near-constant, so one Gauss-Newton
// step per frame (the EKF update) carries the information of all past frames in a 3N x 3N
// covariance at a fixed cost, and cycles without a frame cost one covariance prediction; a window
// would re-linearise and re-solve every frame. The EKF also gives the covariance the planner needs.
//
// When the tracked tip is further than `mismatch_tolerance` from the model's tip m(q) (or from the
// estimate's, if delta is at its bound) on every frame for `mismatch_time`, "model mismatch"
// latches until Reset. Update allocates nothing.
#pragma once

#include <array>

#include "core/base/types.h"
#include "core/loop/plant.h"
#include "core/loop/realistic_plant.h"
#include "core/model/kinematics.h"
#include "core/model/robot_model.h"

namespace tendril {

// One tracker frame of the tip in the world frame.
struct TrackerFrame {
  double time_s = 0;             // plant-clock time at which the pose was measured [s]
  Vec3 position = Vec3::Zero();  // [m]
  bool has_axis = false;
  Vec3 axis = Vec3::UnitZ();  // unit tangent of the backbone at the tip
};

// The tracker frame in a plant reading (false when the tip was not measured).
bool FrameFromReading(const PlantReading& reading, TrackerFrame* frame);

class BackboneObserver {
 public:
  static constexpr int kMaxTendons = 3 * kMaxSegments;
  using VecT = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTendons, 1>;
  using MatT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxTendons,
                             kMaxTendons>;
  // Motor states kept for latency compensation (cycles).
  static constexpr int kHistory = 256;

  // `model` must outlive the observer. The object is large (about 150 kB: the history ring and
  // workspaces), so keep it in a long-lived owner rather than on a thread's stack.
  explicit BackboneObserver(const RobotModel& model);

  // Starts over at `motor_q` (encoders) with the backbone at `effective_q` (e.g. the homed
  // state; null: the motor state), offsets uncertain by `offset_sigma`; clears the mismatch.
  void Reset(double time_s, const VecQ& motor_q, const VecQ* effective_q = nullptr);

  // One cycle: the encoders' state at time_s and, when the tracker delivered one, a frame (frames
  // not newer than the last one used are ignored). No allocation.
  void Update(double time_s, const VecQ& motor_q, const TrackerFrame* frame);

  // The effective actuator state (base from the encoders) and its kinematics.
  const VecQ& estimate() const { return estimate_; }
  const KinematicsWorkspace& kinematics() const { return kin_; }
  // Offsets effective - motor [m] and their covariance [m^2].
  const VecT& offsets() const { return delta_; }
  const MatT& covariance() const { return P_; }

  // The last frame's innovation: tip position [m] (world) and axis [rad, two components].
  const Vec3& position_innovation() const { return innovation_p_; }
  const Eigen::Vector2d& axis_innovation() const { return innovation_a_; }
  // The last frame's distance from the model's tip m(q), without the estimated offsets [m].
  double model_disagreement() const { return disagreement_; }
  // Normalised innovation squared of the last frame (chi^2 with 3 or 5 degrees of freedom).
  double nis() const { return nis_; }
  bool mismatch() const { return mismatch_; }
  const char* mismatch_reason() const { return mismatch_reason_.data(); }
  long long frames_used() const { return frames_used_; }
  long long frames_rejected() const { return frames_rejected_; }  // older than the history

 private:
  // The encoders' state after the play band at time t (linear between stored cycles); false if
  // older than the ring.
  bool MotorAt(double t, VecQ* q) const;
  void Predict(const VecQ& motor_q, double dt);
  void Correct(const TrackerFrame& frame, const VecQ& motor_at_frame);
  void TrackMismatch(const TrackerFrame& frame);
  void ClampOffsets();
  // m(q): the plant model's equivalent tendon lengths at encoder state q.
  void ModelMean(const VecQ& motor_q, VecQ* q);

  const RobotModel& model_;
  const int n_;  // 3N
  VecT delta_;
  MatT P_;
  VecQ estimate_;
  KinematicsWorkspace kin_;
  KinematicsWorkspace frame_kin_;
  TrueBody model_body_;  // scratch of ModelMean
  KinematicsWorkspace model_kin_;
  VecQ mean_;
  VecQ play_;  // encoder state after the plant model's friction play
  std::array<double, kHistory> hist_time_{};
  std::array<VecQ, kHistory> hist_q_{};
  long long hist_count_ = 0;
  double time_ = 0;
  double last_frame_time_ = -1e300;
  double disagree_since_ = -1;  // time of the first frame of the current disagreement, -1: none
  Vec3 innovation_p_ = Vec3::Zero();
  Eigen::Vector2d innovation_a_ = Eigen::Vector2d::Zero();
  double nis_ = 0;
  double disagreement_ = 0;
  bool mismatch_ = false;
  std::array<char, 160> mismatch_reason_{};
  long long frames_used_ = 0;
  long long frames_rejected_ = 0;
};

}  // namespace tendril
