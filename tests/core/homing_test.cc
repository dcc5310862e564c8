// Homing from the tracked tip: exact and noisy poses (straight, bent, near-straight), mis-homed
// priors in both directions, a realistic arm, and refusals with their reasons.
#include "core/estimate/homing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "core/loop/realistic_plant.h"
#include "core/model/kinematics.h"

namespace tendril {
namespace {

RobotModel Arm(int segments) {
  RobotModel m;
  m.name = "test";
  m.segments.resize(segments);
  return m;
}

VecQ ArcQ(const RobotModel& m, const std::vector<std::array<double, 2>>& kappa_phi) {
  VecQ q = m.NeutralQ();
  for (int i = 0; i < m.num_segments(); ++i) {
    q.segment<3>(TendonIndex(i, 0)) =
        TendonsFromArc(m.segments[i], kappa_phi[i][0], kappa_phi[i][1], 0.12);
  }
  return q;
}

TipPose PoseOf(const RobotModel& m, const VecQ& q) {
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  return {ws.frame_o[m.num_segments()], ws.frame_R[m.num_segments()].col(2)};
}

double MaxTendonError(const VecQ& a, const VecQ& b) {
  return (a.tail(a.size() - kBaseDof) - b.tail(b.size() - kBaseDof)).cwiseAbs().maxCoeff();
}

TEST(Homing, OneSegmentClosedFormIsExactStraightBentAndNearStraight) {
  RobotModel m = Arm(1);
  m.base_pose = {0.01, -0.02, 0.03, 0.2, -0.1, 0.4};
  for (const double kappa : {0.0, 1e-4, 0.05, 3.0, 8.0, 12.0}) {
    VecQ truth = ArcQ(m, {{kappa, 2.1}});
    truth.head<6>() = m.NeutralQ().head<6>();
    double residual = 1;
    const VecQ q = SingleSegmentFromPose(m, truth, PoseOf(m, truth), &residual);
    EXPECT_LT(residual, 1e-12) << kappa;
    EXPECT_LT(MaxTendonError(q, truth), 1e-10) << kappa;
  }
}

// The arm is straight while the encoders (the file) say it is bent, and the reverse.
TEST(Homing, OneSegmentMisHomedBothWaysIsHomedOnTheTrackedTip) {
  const RobotModel m = Arm(1);
  const VecQ straight = m.NeutralQ();
  const VecQ bent = ArcQ(m, {{9.0, -0.7}});
  for (const auto& [truth, prior] : {std::pair{straight, bent}, std::pair{bent, straight}}) {
    const HomingResult h = HomeFromTracker(m, prior, PoseOf(m, truth));
    ASSERT_TRUE(h.ok) << h.reason;
    EXPECT_LT(h.position_residual, 1e-6);
    EXPECT_LT(MaxTendonError(h.q, truth), 1e-6);
    EXPECT_GT(h.prior_tip_error, 0.03);  // the file's belief was far off
  }
}

// Tracker noise (Aurora 5-DOF: about 0.5 mm and 0.6 deg): the homed model tip stays within 2 mm
// of the true tip.
TEST(Homing, OneSegmentNoisyPosesStayWithinTwoMillimetres) {
  const RobotModel m = Arm(1);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> tip_err;
  for (int k = 0; k < 300; ++k) {
    const double kappa = k % 3 == 0 ? 0.0 : k % 3 == 1 ? 0.2 * u(rng) : 10 * u(rng);
    const VecQ truth = ArcQ(m, {{kappa, 6.28 * u(rng)}});
    TipPose pose = PoseOf(m, truth);
    const Vec3 true_tip = pose.position;
    pose.position += 0.0005 * Vec3(n(rng), n(rng), n(rng));
    pose.axis = (pose.axis + 0.01 * Vec3(n(rng), n(rng), n(rng))).normalized();
    const HomingResult h = HomeFromTracker(m, m.NeutralQ(), pose);
    ASSERT_TRUE(h.ok) << h.reason;
    tip_err.push_back((TipPosition(m, h.q) - true_tip).norm());
  }
  std::sort(tip_err.begin(), tip_err.end());
  std::printf("one segment, noisy poses: homed tip error median %.2f mm, max %.2f mm\n",
              1e3 * tip_err[tip_err.size() / 2], 1e3 * tip_err.back());
  EXPECT_LT(tip_err.back(), 0.002);
}

// Three segments: 9 tendons from a 5-DOF pose; the encoders' belief carries the rest.
TEST(Homing, ThreeSegmentsFitTheTipWithTheEncodersAsPrior) {
  const RobotModel m = Arm(3);
  const VecQ truth = ArcQ(m, {{4.0, 0.3}, {6.0, 2.0}, {3.0, -1.0}});
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 0.001);
  VecQ prior = truth;  // the encoders after some drift: 1 mm per tendon
  for (int i = kBaseDof; i < m.dof(); ++i) prior[i] += n(rng);
  const TipPose pose = PoseOf(m, truth);
  const HomingResult h = HomeFromTracker(m, prior, pose);
  ASSERT_TRUE(h.ok) << h.reason;
  EXPECT_LT(h.position_residual, 0.0002);
  EXPECT_LT(h.axis_residual, 0.005);
  // Every PSP (3 per segment) of the homed arm near the true one.
  KinematicsWorkspace a, b;
  UpdateKinematics(m, h.q, &a);
  UpdateKinematics(m, truth, &b);
  double worst = 0;
  for (int s = 0; s < 3; ++s) {
    for (int p = 1; p <= 3; ++p) {
      worst = std::max(worst, (PointPosition(a, s, p / 3.0) - PointPosition(b, s, p / 3.0)).norm());
    }
  }
  std::printf("three segments, prior 1 mm off: tip residual %.3f mm, worst PSP %.2f mm\n",
              1e3 * h.position_residual, 1e3 * worst);
  EXPECT_LT(worst, 0.003);
}

// Mis-homed three-segment arm (straight vs the file's bend, both ways): homed on the tracked tip
// within 2 mm, or refused; never accepted further off.
TEST(Homing, ThreeSegmentsMisHomedReachTheTipOrRefuse) {
  const RobotModel m = Arm(3);
  const VecQ straight = m.NeutralQ();
  const VecQ bent = ArcQ(m, {{3.0, 0.0}, {3.0, 0.0}, {3.0, 0.0}});
  for (const auto& [truth, prior] : {std::pair{straight, bent}, std::pair{bent, straight}}) {
    const TipPose pose = PoseOf(m, truth);
    const HomingResult h = HomeFromTracker(m, prior, pose);
    if (h.ok) {
      EXPECT_LT((TipPosition(m, h.q) - pose.position).norm(), 0.002);
    } else {
      EXPECT_NE(h.reason.find("homing refused"), std::string::npos);
    }
    std::printf("three segments mis-homed: ok %d, tip residual %.2f mm, prior was %.1f mm off\n",
                h.ok, 1e3 * h.position_residual, 1e3 * h.prior_tip_error);
  }
}

// A tracked tip the model cannot reach is refused with the distance; so is an impossible axis and a
// pose that needs tendons beyond their limits.
TEST(Homing, RefusesPosesTheModelCannotReach) {
  for (const int segments : {1, 3}) {
    const RobotModel m = Arm(segments);
    const HomingResult far = HomeFromTracker(m, m.NeutralQ(), {Vec3(0.3, 0.0, 0.5), Vec3::UnitZ()});
    EXPECT_FALSE(far.ok);
    EXPECT_NE(far.reason.find("cannot reach the tracked tip"), std::string::npos) << far.reason;
    EXPECT_GT(far.position_residual, m.estimation.homing_tolerance);
  }
  const RobotModel one = Arm(1);
  // Straight up at the straight arm's tip, but the axis pointing sideways.
  const HomingResult axis = HomeFromTracker(one, one.NeutralQ(), {Vec3(0, 0, 0.12), Vec3::UnitX()});
  EXPECT_FALSE(axis.ok);
  EXPECT_NE(axis.reason.find("homing refused"), std::string::npos) << axis.reason;
  // Bent through 3 rad: reachable geometrically but beyond (1 +- zeta) L.
  RobotModel free = Arm(1);
  free.segments[0].max_strain = 0.9;
  const TipPose tight = PoseOf(free, ArcQ(free, {{25.0, 0.0}}));
  const HomingResult limit = HomeFromTracker(one, one.NeutralQ(), tight);
  EXPECT_FALSE(limit.ok);
  EXPECT_NE(limit.reason.find("outside"), std::string::npos) << limit.reason;
}

// The realistic arm (not the model), powered up straight while its encoders read the file's bend:
// homing from its tracked tip lands the model tip within 2 mm of the true tip.
TEST(Homing, RealisticArmMisHomedIsHomedWithinTwoMillimetres) {
  const RobotModel m = LoadRobotModel("prototype-realistic");
  for (const double kappa : {0.0, 6.0}) {
    const VecQ truth_motor = ArcQ(m, {{kappa, 1.0}});
    RealisticPlant::Options o;
    o.encoder_start = ArcQ(m, {{kappa > 0 ? 0.0 : 7.0, -0.5}});  // what the file says
    RealisticPlant plant(m, truth_motor, o);
    std::string error;
    ASSERT_TRUE(plant.Start(&error)) << error;
    PlantReading r;
    plant.Read(&r);
    const HomingResult h = HomeFromTracker(m, r.q, {r.tip, r.tip_axis});
    ASSERT_TRUE(h.ok) << h.reason;
    const double err = (TipPosition(m, h.q) - plant.body().tip()).norm();
    std::printf("realistic prototype, kappa %.0f, mis-homed by %.1f mm: homed tip error %.3f mm\n",
                kappa, 1e3 * h.prior_tip_error, 1e3 * err);
    EXPECT_LT(err, 0.002);
  }
}

}  // namespace
}  // namespace tendril
