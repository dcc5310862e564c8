// The backbone observer against the realistic plant: on a moving trajectory, with the Aurora's
// frame rate, latency and noise, every PSP of the estimated backbone stays within 3 mm of the true
// body; a gross disagreement latches the mismatch; no allocation per update.
#include "core/estimate/backbone_observer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/alloc/alloc_counter.h"
#include "core/loop/realistic_plant.h"

namespace tendril {
namespace {

// Each segment sweeps its bend: kappa_i(t) = 4 + 2 sin(t + i) 1/m, phi_i(t) = 0.5 t + i.
VecQ TrajectoryAt(const RobotModel& m, double t) {
  VecQ q = m.NeutralQ();
  for (int i = 0; i < m.num_segments(); ++i) {
    q.segment<3>(TendonIndex(i, 0)) = TendonsFromArc(m.segments[i], 4 + 2 * std::sin(t + i),
                                                     0.5 * t + i, m.segments[i].normal_length);
  }
  return q;
}

struct RunResult {
  double observer_max = 0;  // worst PSP error of the estimate after the first second [m]
  double observer_rms = 0;  // rms over cycles of the worst PSP error [m]
  double model_max = 0;     // the same for the motor-side model (no observer) [m]
  double mean_max = 0;      // the same for the observer's plant model without offsets [m]
  double tip_max = 0;       // worst tip error of the estimate [m]
  bool mismatch = false;
  double mismatch_at = -1;  // time the mismatch latched [s]
};

// Runs `seconds` of the trajectory at 1 kHz on a realistic plant with a 40 Hz tracker delayed by
// 10 ms; frames shifted by `frame_bias` (a wrong registration) when given.
RunResult RunTrajectory(const RobotModel& m, const RobotModel& observer_model, double seconds,
                        const Vec3& frame_bias = Vec3::Zero()) {
  RealisticPlant::Options o;
  o.tracker_period = 0.025;
  o.tracker_latency = 0.010;
  o.tracker_noise = 0.0003;
  o.seed = 7;
  const double dt = 0.001;
  RealisticPlant plant(m, TrajectoryAt(m, 0), o);
  std::string error;
  EXPECT_TRUE(plant.Start(&error)) << error;
  BackboneObserver obs(observer_model);
  PlantReading r;
  plant.Read(&r);
  obs.Reset(r.time_s, r.q);
  RunResult res;
  double sum_sq = 0;
  long long n = 0;
  KinematicsWorkspace model_kin, scratch_kin, mean_kin;
  TrueBody scratch_body;
  const int cycles = static_cast<int>(seconds / dt);
  for (int k = 0; k < cycles; ++k) {
    plant.Read(&r);
    TrackerFrame f;
    const bool has = FrameFromReading(r, &f);
    f.position += frame_bias;
    obs.Update(r.time_s, r.q, has ? &f : nullptr);
    if (obs.mismatch() && !res.mismatch) {
      res.mismatch = true;
      res.mismatch_at = r.time_s;
    }
    if (r.time_s >= 1.0) {
      UpdateKinematics(m, r.q, &model_kin);
      VecQ mean;
      ModelEquivalentTendons(observer_model, r.q, 4, &scratch_body, &scratch_kin, &mean);
      UpdateKinematics(m, mean, &mean_kin);
      double worst = 0, worst_model = 0, worst_mean = 0;
      for (int s = 0; s < m.num_segments(); ++s) {
        for (int p = 1; p <= 3; ++p) {
          const Vec3 truth = plant.body().Point(s, p / 3.0);
          worst = std::max(worst, (PointPosition(obs.kinematics(), s, p / 3.0) - truth).norm());
          worst_model =
              std::max(worst_model, (PointPosition(model_kin, s, p / 3.0) - truth).norm());
          worst_mean = std::max(worst_mean, (PointPosition(mean_kin, s, p / 3.0) - truth).norm());
        }
      }
      res.observer_max = std::max(res.observer_max, worst);
      res.model_max = std::max(res.model_max, worst_model);
      res.mean_max = std::max(res.mean_max, worst_mean);
      res.tip_max = std::max(
          res.tip_max, (obs.kinematics().frame_o[m.num_segments()] - plant.body().tip()).norm());
      sum_sq += worst * worst;
      ++n;
    }
    const VecQ next = TrajectoryAt(m, (k + 1) * dt);
    plant.Command((next - plant.motor_q()) / dt, dt);
  }
  res.observer_rms = std::sqrt(sum_sq / std::max<long long>(1, n));
  return res;
}

// The observer's robot file as calibrated against the real arm: EA 30 % high, EI 20 % high, mass
// 20 % low, friction play 20 % low.
RobotModel Calibrated(const RobotModel& plant) {
  RobotModel m = plant;
  m.plant_model.tendon_stiffness *= 1.3;
  m.plant_model.bending_stiffness *= 1.2;
  m.plant_model.mass_per_length *= 0.8;
  m.plant_model.backlash *= 0.8;
  return m;
}

TEST(BackboneObserver, EstimateStaysWithinThreeMillimetresOfTheRealisticBody) {
  for (const char* name : {"prototype-realistic", "paper-sim-realistic"}) {
    const RobotModel m = LoadRobotModel(name);
    const RunResult res = RunTrajectory(m, Calibrated(m), 12.0);
    std::printf(
        "%s: worst PSP error, observer %.2f mm (rms %.2f mm, tip %.2f mm), "
        "motor-side model %.2f mm, plant model alone %.2f mm\n",
        name, 1e3 * res.observer_max, 1e3 * res.observer_rms, 1e3 * res.tip_max,
        1e3 * res.model_max, 1e3 * res.mean_max);
    EXPECT_LT(res.observer_max, 0.003) << name;
    EXPECT_LT(res.observer_max, res.model_max) << name;
    EXPECT_FALSE(res.mismatch) << name;
    // With a robot file that knows only constant curvature, the offsets alone carry the model
    // error: the tip is corrected, the body less so.
    RobotModel cc = m;
    cc.plant_model = PlantModelConfig();
    const RunResult plain = RunTrajectory(m, cc, 12.0);
    std::printf(
        "%s, constant-curvature observer: worst PSP %.2f mm (rms %.2f mm, tip %.2f mm), "
        "mismatch %s\n",
        name, 1e3 * plain.observer_max, 1e3 * plain.observer_rms, 1e3 * plain.tip_max,
        plain.mismatch ? "latched" : "no");
    EXPECT_LT(plain.tip_max, res.model_max) << name;
  }
}

TEST(BackboneObserver, GrossDisagreementLatchesModelMismatch) {
  const RobotModel m = LoadRobotModel("paper-sim-realistic");
  const RunResult res = RunTrajectory(m, Calibrated(m), 3.0, Vec3(0.03, 0, 0));
  EXPECT_TRUE(res.mismatch);
  EXPECT_GE(res.mismatch_at, m.estimation.mismatch_time);
  EXPECT_LT(res.mismatch_at, m.estimation.mismatch_time + 0.2);
}

TEST(BackboneObserver, ReportsInnovationCovarianceAndTheMismatchReason) {
  const RobotModel m = LoadRobotModel("prototype-realistic");
  BackboneObserver obs(m);
  const VecQ q = m.NeutralQ();
  obs.Reset(0, q);
  const double p0 = obs.covariance()(0, 0);
  TrackerFrame f;
  f.has_axis = true;
  f.position = Vec3(0.02, 0, 0.12);  // 2 cm beside the straight arm's tip
  for (int k = 1; k <= 1000; ++k) {
    f.time_s = k * 0.001;
    obs.Update(k * 0.001, q, &f);
  }
  EXPECT_TRUE(obs.mismatch());
  EXPECT_NE(std::string(obs.mismatch_reason()).find("model mismatch"), std::string::npos);
  EXPECT_GT(obs.position_innovation().norm(), m.estimation.mismatch_tolerance);
  EXPECT_GT(obs.nis(), 0);
  EXPECT_LT(obs.covariance()(0, 0), p0);  // frames informed the offsets
  // The offsets never leave their bound.
  EXPECT_LE(obs.offsets().cwiseAbs().maxCoeff(), m.estimation.max_offset + 1e-15);
  // A frame older than the history (256 cycles) is not used.
  for (int k = 1; k <= 300; ++k) obs.Update(1 + k * 0.001, q, nullptr);
  TrackerFrame old = f;
  old.time_s = 1.02;
  obs.Update(1.301, q, &old);
  EXPECT_EQ(obs.frames_rejected(), 1);
  obs.Reset(1.6, q);
  EXPECT_FALSE(obs.mismatch());
}

TEST(BackboneObserver, UpdateAllocatesNothing) {
  const RobotModel m = LoadRobotModel("paper-sim-realistic");
  BackboneObserver obs(m);
  const VecQ q = m.NeutralQ();
  obs.Reset(0, q);
  TrackerFrame f;
  f.has_axis = true;
  f.position = Vec3(0.001, 0, 0.36);
  const long long before = ThreadAllocationCount();
  for (int k = 1; k <= 200; ++k) {
    f.time_s = (k - 5) * 0.001;
    obs.Update(k * 0.001, q, k % 25 == 0 ? &f : nullptr);
  }
  EXPECT_EQ(ThreadAllocationCount() - before, 0);
  EXPECT_EQ(obs.frames_used(), 8);
}

}  // namespace
}  // namespace tendril
