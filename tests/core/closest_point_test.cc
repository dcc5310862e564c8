// Closest point of a segment's arc against brute-force sampling.
#include "core/model/closest_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tendril {
namespace {

RobotModel Arm() {
  RobotModel m;
  m.name = "test";
  for (int i = 0; i < 3; ++i) {
    SegmentSpec s;
    s.tendon_offset = 0.4 * i;
    m.segments.push_back(s);
  }
  return m;
}

// Dense sampling plus a local parabola-free check: the smallest sampled distance.
double BruteForceDistance(const KinematicsWorkspace& ws, int seg, const Vec3& c, double* xi) {
  constexpr int kSamples = 20000;
  double best = 1e9;
  for (int k = 0; k <= kSamples; ++k) {
    const double x = static_cast<double>(k) / kSamples;
    const double d = (PointPosition(ws, seg, x) - c).norm();
    if (d < best) {
      best = d;
      *xi = x;
    }
  }
  return best;
}

void ExpectMatchesBruteForce(const RobotModel& m, const VecQ& q, const Vec3& c) {
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  for (int s = 0; s < m.num_segments(); ++s) {
    double xi_brute = 0;
    const double brute = BruteForceDistance(ws, s, c, &xi_brute);
    const ArcClosestPoint cp = ClosestPointOnSegment(ws, s, c);
    // Never worse than sampling, and within the sampling resolution of it.
    EXPECT_LE(cp.distance, brute + 1e-12) << "segment " << s;
    EXPECT_NEAR(cp.distance, brute, 1e-8) << "segment " << s;
    EXPECT_NEAR((cp.position - c).norm(), cp.distance, 1e-12);
    EXPECT_NEAR((PointPosition(ws, s, cp.xi) - cp.position).norm(), 0, 1e-12);
    // An interior minimum is a stationary point: the offset is normal to the tangent.
    if (cp.xi > 1e-9 && cp.xi < 1 - 1e-9) {
      const Vec3 t = PointFrame(ws, s, cp.xi).linear().col(2);
      EXPECT_NEAR((cp.position - c).dot(t), 0, 1e-10);
    }
    // The bounding sphere really bounds.
    EXPECT_LE(SegmentDistanceBound(ws, s, c), cp.distance + 1e-12);
  }
}

TEST(ClosestPoint, MatchesBruteForceAtRandomConfigurations) {
  const RobotModel m = Arm();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 60; ++trial) {
    VecQ q = m.NeutralQ();
    for (int i = 0; i < 3; ++i) q[i] = 0.05 * u(rng);
    for (int i = 3; i < 6; ++i) q[i] = 0.5 * u(rng);
    for (int s = 0; s < 3; ++s) {
      for (int j = 0; j < 3; ++j) q[TendonIndex(s, j)] = 0.12 * (1 + 0.28 * u(rng));
    }
    const Vec3 c = TipPosition(m, q) * 0.5 * (1 + u(rng)) + 0.08 * Vec3(u(rng), u(rng), u(rng));
    ExpectMatchesBruteForce(m, q, c);
  }
}

TEST(ClosestPoint, MatchesBruteForceWhenExactlyStraight) {
  const RobotModel m = Arm();
  const VecQ q = m.NeutralQ();  // every segment exactly straight: kappa = 0
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 30; ++trial) {
    const Vec3 c(0.05 * u(rng), 0.05 * u(rng), 0.2 + 0.25 * u(rng));
    ExpectMatchesBruteForce(m, q, c);
  }
  // On a straight segment the answer is the clamped projection on the line.
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  const ArcClosestPoint cp = ClosestPointOnSegment(ws, 1, Vec3(0.03, 0, 0.15));
  EXPECT_NEAR(cp.xi, 0.25, 1e-12);
  EXPECT_NEAR(cp.distance, 0.03, 1e-12);
}

TEST(ClosestPoint, MatchesBruteForceNearlyStraightAndStronglyBent) {
  const RobotModel m = Arm();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double kappa : {1e-7, 1e-3, 0.5, 8.0, 20.0, 25.0}) {
    VecQ q = m.NeutralQ();
    for (int s = 0; s < 3; ++s) {
      q.segment<3>(TendonIndex(s, 0)) = TendonsFromArc(m.segments[s], kappa, 1.3 * s, 0.12);
    }
    for (int trial = 0; trial < 10; ++trial) {
      const Vec3 c = TipPosition(m, q) * 0.5 * (1 + u(rng)) + 0.06 * Vec3(u(rng), u(rng), u(rng));
      ExpectMatchesBruteForce(m, q, c);
    }
  }
}

}  // namespace
}  // namespace tendril
