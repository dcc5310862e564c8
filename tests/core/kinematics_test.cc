// Kinematics against closed forms and the analytic Jacobian against central finite differences.
#include "core/model/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "core/base/config_error.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

RobotModel ThreeSegmentArm() {
  RobotModel m;
  m.name = "test";
  for (int i = 0; i < 3; ++i) {
    SegmentSpec s;
    s.tendon_radius = 0.0134;
    s.normal_length = 0.12;
    s.tendon_offset = 0.3 * i;  // exercise non-zero offsets
    m.segments.push_back(s);
  }
  return m;
}

// A random valid q: base pose anywhere, tendons inside (1 +- zeta) L.
VecQ RandomQ(const RobotModel& m, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  VecQ q = m.NeutralQ();
  for (int i = 0; i < 3; ++i) q[i] = 0.2 * u(*rng);
  for (int i = 3; i < 6; ++i) q[i] = 1.5 * u(*rng);
  for (int s = 0; s < m.num_segments(); ++s) {
    const double L = m.segments[s].normal_length;
    for (int j = 0; j < 3; ++j) q[TendonIndex(s, j)] = L * (1 + 0.25 * u(*rng));
  }
  return q;
}

TEST(ShapeFromTendons, MatchesDesignFormulas) {
  SegmentSpec spec;
  const Vec3 l(0.11, 0.125, 0.13);
  const SegmentShape sh = ShapeFromTendons(spec, l);
  const double d = spec.tendon_radius;
  const double sum = l.sum();
  const double kappa =
      2 * std::sqrt(l.squaredNorm() - l[0] * l[1] - l[0] * l[2] - l[1] * l[2]) / (d * sum);
  const double phi = std::atan2(std::sqrt(3.0) * (l[2] - l[1]), l[1] + l[2] - 2 * l[0]);
  EXPECT_NEAR(sh.s, sum / 3, 1e-15);
  EXPECT_NEAR(sh.kappa(), kappa, 1e-12);
  EXPECT_NEAR(sh.phi(), phi, 1e-12);
  // Bends toward the shortest tendon (tendon 1 at beta = 0): phi near 0.
  EXPECT_LT(std::abs(sh.phi()), M_PI / 3);
}

TEST(ShapeFromTendons, RoundTripsThroughTendonsFromArc) {
  SegmentSpec spec;
  spec.tendon_offset = 0.7;
  const Vec3 l = TendonsFromArc(spec, 5.0, -2.0, 0.1);
  const SegmentShape sh = ShapeFromTendons(spec, l);
  EXPECT_NEAR(sh.kappa(), 5.0, 1e-12);
  EXPECT_NEAR(sh.phi(), -2.0, 1e-12);
  EXPECT_NEAR(sh.s, 0.1, 1e-15);
}

TEST(Kinematics, StraightArmIsAVerticalLineOfTotalLength) {
  const RobotModel m = ThreeSegmentArm();
  KinematicsWorkspace ws;
  UpdateKinematics(m, m.NeutralQ(), &ws);
  for (int i = 0; i <= 3; ++i) {
    EXPECT_NEAR(ws.frame_o[i].x(), 0, 1e-15);
    EXPECT_NEAR(ws.frame_o[i].y(), 0, 1e-15);
    EXPECT_NEAR(ws.frame_o[i].z(), 0.12 * i, 1e-15);
  }
  const Vec3 mid = PointPosition(ws, 1, 0.5);
  EXPECT_NEAR(mid.z(), 0.18, 1e-15);
}

TEST(Kinematics, SingleArcMatchesWebsterJonesClosedForm) {
  RobotModel m;
  m.name = "one";
  m.segments.resize(1);
  const double kappa = 4.0, phi = 0.9, s = 0.11;
  const Vec3 l = TendonsFromArc(m.segments[0], kappa, phi, s);
  VecQ q = m.NeutralQ();
  q.tail<3>() = l;
  for (double xi : {0.0, 0.3, 1.0}) {
    KinematicsWorkspace ws;
    UpdateKinematics(m, q, &ws);
    const Vec3 x = PointPosition(ws, 0, xi);
    const double t = kappa * xi * s;
    EXPECT_NEAR(x.x(), std::cos(phi) * (1 - std::cos(t)) / kappa, 1e-14);
    EXPECT_NEAR(x.y(), std::sin(phi) * (1 - std::cos(t)) / kappa, 1e-14);
    EXPECT_NEAR(x.z(), std::sin(t) / kappa, 1e-14);
  }
  // Tip frame equals Rz(phi) Ry(kappa s) Rz(-phi).
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  const Mat3 R =
      (Eigen::AngleAxisd(phi, Vec3::UnitZ()) * Eigen::AngleAxisd(kappa * s, Vec3::UnitY()) *
       Eigen::AngleAxisd(-phi, Vec3::UnitZ()))
          .toRotationMatrix();
  EXPECT_LT((ws.frame_R[1] - R).norm(), 1e-13);
}

TEST(Kinematics, BasePoseMovesTheWholeArm) {
  const RobotModel m = ThreeSegmentArm();
  VecQ q = m.NeutralQ();
  q[0] = 0.1;
  q[1] = -0.2;
  q[2] = 0.3;
  q[3] = M_PI / 2;  // roll +90 deg about x: base +z maps to world -y
  const Vec3 tip = TipPosition(m, q);
  EXPECT_NEAR(tip.x(), 0.1, 1e-14);
  EXPECT_NEAR(tip.y(), -0.2 - 0.36, 1e-14);
  EXPECT_NEAR(tip.z(), 0.3, 1e-14);
}

TEST(Kinematics, ContinuousThroughStraight) {
  // Tendon lengths approaching equality: the position must converge to the straight one.
  const RobotModel m = ThreeSegmentArm();
  const Vec3 straight = TipPosition(m, m.NeutralQ());
  for (double eps : {1e-3, 1e-6, 1e-9, 1e-12, 0.0}) {
    VecQ q = m.NeutralQ();
    q[TendonIndex(0, 0)] -= eps;
    q[TendonIndex(1, 2)] += eps;
    const Vec3 tip = TipPosition(m, q);
    ASSERT_TRUE(tip.allFinite());
    EXPECT_LT((tip - straight).norm(), 100 * eps + 1e-15);
  }
}

// Central finite difference of the position of (segment, xi) with respect to q.
Jac3 NumericJacobian(const RobotModel& m, const VecQ& q, int segment, double xi) {
  Jac3 J(3, m.dof());
  const double h = 1e-6;
  for (int c = 0; c < m.dof(); ++c) {
    VecQ qp = q, qm = q;
    qp[c] += h;
    qm[c] -= h;
    KinematicsWorkspace wp, wm;
    UpdateKinematics(m, qp, &wp);
    UpdateKinematics(m, qm, &wm);
    J.col(c) = (PointPosition(wp, segment, xi) - PointPosition(wm, segment, xi)) / (2 * h);
  }
  return J;
}

void ExpectJacobianMatches(const RobotModel& m, const VecQ& q) {
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  for (int seg = 0; seg < m.num_segments(); ++seg) {
    for (double xi : {0.0, 1.0 / 3, 0.5, 1.0}) {
      Vec3 x;
      Jac3 J;
      PointJacobian(m, ws, seg, xi, &x, &J);
      const Jac3 Jn = NumericJacobian(m, q, seg, xi);
      EXPECT_LT((x - PointPosition(ws, seg, xi)).norm(), 1e-15);
      ASSERT_TRUE(J.allFinite());
      EXPECT_LT((J - Jn).cwiseAbs().maxCoeff(), 1e-7)
          << "segment " << seg << " xi " << xi << "\nanalytic\n"
          << J << "\nnumeric\n"
          << Jn;
    }
  }
}

TEST(PointJacobian, MatchesFiniteDifferencesAtRandomConfigurations) {
  const RobotModel m = ThreeSegmentArm();
  std::mt19937 rng(42);
  for (int trial = 0; trial < 30; ++trial) ExpectJacobianMatches(m, RandomQ(m, &rng));
}

TEST(PointJacobian, MatchesFiniteDifferencesWhenExactlyStraight) {
  const RobotModel m = ThreeSegmentArm();
  VecQ q = m.NeutralQ();
  ExpectJacobianMatches(m, q);
  // One straight segment between bent ones.
  std::mt19937 rng(7);
  q = RandomQ(m, &rng);
  for (int j = 0; j < 3; ++j) q[TendonIndex(1, j)] = 0.115;
  ExpectJacobianMatches(m, q);
}

TEST(PointJacobian, MatchesFiniteDifferencesNearlyStraight) {
  // Around the series/closed-form switch of the arc coefficients.
  const RobotModel m = ThreeSegmentArm();
  for (double kappa : {1e-4, 1.0, 1.6, 1.7, 1.8, 2.0}) {
    VecQ q = m.NeutralQ();
    for (int s = 0; s < 3; ++s) {
      q.segment<3>(TendonIndex(s, 0)) = TendonsFromArc(m.segments[s], kappa, 0.4 * s, 0.11);
    }
    ExpectJacobianMatches(m, q);
  }
}

TEST(PointJacobian, VelocityIdentity) {
  // J * qdot equals the finite-difference velocity of the point along a random direction.
  const RobotModel m = ThreeSegmentArm();
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  const VecQ q = RandomQ(m, &rng);
  VecQ qdot(m.dof());
  for (int i = 0; i < m.dof(); ++i) qdot[i] = 0.01 * n(rng);
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  Vec3 x;
  Jac3 J;
  PointJacobian(m, ws, 2, 1.0, &x, &J);
  const double h = 1e-6;
  const Vec3 v = (TipPosition(m, q + h * qdot) - TipPosition(m, q - h * qdot)) / (2 * h);
  EXPECT_LT((J * qdot - v).norm(), 1e-9);
}

TEST(RobotModel, LoadsShippedRobots) {
  const RobotModel sim = LoadRobotModel("paper-sim");
  EXPECT_EQ(sim.num_segments(), 3);
  EXPECT_EQ(sim.dof(), 15);
  EXPECT_DOUBLE_EQ(sim.segments[0].normal_length, 0.12);
  EXPECT_DOUBLE_EQ(sim.segments[0].tendon_radius, 0.0134);
  const RobotModel t1 = LoadRobotModel("paper-table1");
  EXPECT_DOUBLE_EQ(t1.segments[2].normal_length, 0.012);
  const RobotModel proto = LoadRobotModel("prototype");
  EXPECT_EQ(proto.num_segments(), 1);
  for (bool locked : proto.base_locked) EXPECT_TRUE(locked);
}

TEST(RobotModel, RejectsNonScalarKeysAndLockedEntries) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  // Found by fuzzing the robot loader: these escaped as uncaught yaml-cpp exceptions.
  for (const char* body :
       {"name: r\n[a, b]: 1\n", "name: r\nsegments: [{length: 0.1}]\nbase: {locked: [[x]]}\n"}) {
    const std::string path = tmp_dir.File("robot-bad.yaml");
    std::ofstream(path) << body;
    EXPECT_THROW(LoadRobotModel(path), ConfigError) << body;
  }
}

TEST(RobotModel, RejectsUnknownRobotWithPath) {
  try {
    LoadRobotModel("no-such-robot");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-robot.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace tendril
