// A simulated arm that is not the planner's model (docs/USER_GUIDE.md, A plant that is not the
// model; docs/KEYS.md, Robot file: `plant_model`). The motors move exactly as in
// SimulatedPlant (speed limits, tendon bounds), and the encoders read the motor side; between a
// motor and the backbone each tendon passes, in this order,
//   1. friction with hysteresis: a play (backlash) band of half-width b, the tendon side follows
//      the motor only after the motor has taken up the band;
//   2. slack: a dead band of half-width `slack` around the normal length L;
//   3. compliance: the tendon stretches by T / EA under its tension T, the pretension plus the
//      share of the backbone's elastic bending moment EI kappa that it carries;
// and the backbone bends under its own weight (a Kirchhoff rod, small deflection: the gravity
// moment evaluated on the current shape divided by EI is added to the constant curvature of
// each segment, three fixed-point passes). The true body (tracker, metrics) is that shape.
#pragma once

#include <array>
#include <memory>
#include <random>

#include "core/loop/plant.h"
#include "core/loop/simulated_plant.h"
#include "core/model/kinematics.h"
#include "core/model/robot_model.h"

namespace tendril {

// Integration steps per segment of the sagging backbone.
inline constexpr int kSagSteps = 16;

// The true backbone: per integration step its start frame and its (constant) bending vector.
class TrueBody {
 public:
  // Shape of the arm whose tendons (as the backbone sees them) are `effective_q`, under the
  // robot's gravity sag, integrated in `steps` (1..kSagSteps) per segment. `kin` is scratch. No
  // allocation.
  void Update(const RobotModel& model, const VecQ& effective_q, KinematicsWorkspace* kin,
              int steps = kSagSteps);

  // World position of the backbone point at fraction xi of segment `segment` [m].
  Vec3 Point(int segment, double xi) const;
  const Vec3& tip() const { return p_[steps_]; }
  // Unit tangent at the tip, world.
  Vec3 tip_axis() const { return R_[steps_].col(2); }
  // World frame at the base of step k (k = 0 .. N kSagSteps).
  const Mat3& step_rotation(int k) const { return R_[k]; }
  // World frame at the start of segment i (i = 0..N; N: the tip frame).
  const Mat3& segment_rotation(int i) const { return R_[i * steps_per_segment_]; }

 private:
  void Integrate(const KinematicsWorkspace& kin);
  void AddGravityCurvature(const RobotModel& model, const KinematicsWorkspace& kin);

  static constexpr int kMaxSteps = kMaxSegments * kSagSteps;
  int num_segments_ = 0;
  int steps_per_segment_ = kSagSteps;
  int steps_ = 0;
  std::array<double, kMaxSteps> ux_{}, uy_{}, h_{};  // bending vector [1/m], step length [m]
  std::array<Vec3, kMaxSteps + 1> p_{};
  std::array<Mat3, kMaxSteps + 1> R_{};
};

// Tendon lengths the backbone sees for tendon-side lengths `tendon_q` (after friction): slack
// dead band, then stretch under tension (docs above). Base entries are copied.
void EffectiveTendons(const RobotModel& model, const VecQ& tendon_q, VecQ* effective_q);

// The constant-curvature tendon lengths that stand for the robot's plant model at motor state
// `motor_q`, friction aside (it has memory): slack and stretch (EffectiveTendons), then per segment
// the arc whose end frame, relative to its start frame, matches the sagging body's
// (`steps` per segment; `body` and `kin` are scratch). Base entries are copied. No allocation.
void ModelEquivalentTendons(const RobotModel& model, const VecQ& motor_q, int steps, TrueBody* body,
                            KinematicsWorkspace* kin, VecQ* equivalent_q);

class RealisticPlant : public Plant {
 public:
  struct Options {
    double tracker_noise = 0;  // 1 sigma per axis of the tracked tip [m]
    unsigned long long seed = 1;
    double tracker_period = 0;   // time between tracker frames; 0: one per cycle [s]
    double tracker_latency = 0;  // age of a frame when it is first read [s]
    // What the encoders read at power-up (incremental encoders read the file's belief, not the
    // arm); empty: the true initial motor positions.
    VecQ encoder_start;
  };

  // The motors start at `initial_q` (base pose and motor-side tendon lengths); the friction
  // bands start centred.
  RealisticPlant(const RobotModel& model, const VecQ& initial_q, Options options);
  RealisticPlant(const RobotModel& model, const VecQ& initial_q)
      : RealisticPlant(model, initial_q, Options()) {}

  const char* Name() const override { return "realistic"; }
  bool Start(std::string* error) override;
  void Stop() override {}
  PlantStatus Read(PlantReading* reading) override;
  PlantStatus Command(const VecQ& qdot, double dt) override;
  const TrueBody* true_body() const override { return &body_; }
  bool measures_model_tip() const override { return false; }

  // Motor-side actuator state (what the encoders measure, before their power-up offset).
  const VecQ& motor_q() const { return motors_.q(); }
  // Tendon lengths the backbone sees (the constant-curvature part of the true shape).
  const VecQ& effective_q() const { return effective_; }
  const TrueBody& body() const { return body_; }
  double time() const { return time_; }

 private:
  struct Sample {
    double time = 0;
    Vec3 tip = Vec3::Zero();
    Vec3 axis = Vec3::UnitZ();
  };
  void UpdateBody();
  void EmitFrame(double sample_time);

  const RobotModel& model_;
  Options options_;
  SimulatedPlant motors_;
  VecQ tendon_side_;  // after the friction play band
  VecQ effective_;
  VecQ encoder_offset_;
  TrueBody body_;
  KinematicsWorkspace kin_;
  double time_ = 0;
  static constexpr int kHistory = 512;  // cycles of true tip history for delayed frames
  std::array<Sample, kHistory> history_{};
  long long samples_ = 0;
  Sample frame_;  // the newest frame the tracker delivered (noise included)
  bool has_frame_ = false;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// The simulated plant a robot file asks for: SimulatedPlant when its `plant_model` is ideal,
// otherwise a RealisticPlant (frames every cycle, no latency).
std::unique_ptr<Plant> MakeModelPlant(const RobotModel& model, const VecQ& initial_q,
                                      double tracker_noise_m = 0, unsigned long long seed = 1);

}  // namespace tendril
