// Figure data from recordings, and tick placement.
#include "core/record/figures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tendril {
namespace {

Recording MakeRecording() {
  const Scenario sc = LoadScenario("e-prototype-line");
  Recording rec;
  rec.header.dof = sc.robot.dof();
  for (int i = 0; i < 10; ++i) {
    RecordedCycle c;
    c.time = i * 0.1;
    c.q = sc.initial_q;
    c.q[TendonIndex(0, 0)] = sc.robot.segments[0].normal_length * (1 - 0.03 * i);
    c.tip = TipPosition(sc.robot, c.q);
    c.target = c.tip + Vec3(0.001 * i, 0, 0);
    c.obstacles.push_back({Vec3(0.05, 0, 0.1), 0.01});
    rec.cycles.push_back(c);
  }
  return rec;
}

TEST(Figures, DistancesAreCentreToBackboneAndToTarget) {
  const Scenario sc = LoadScenario("e-prototype-line");
  const Recording rec = MakeRecording();
  const PlotSpec p = MakeFigure(rec, sc.robot, Figure::kDistances);
  ASSERT_EQ(p.series.size(), 2u);
  ASSERT_EQ(p.series[0].y.size(), 10u);
  // Brute force: closest of 2000 backbone samples to the obstacle centre.
  KinematicsWorkspace kin;
  UpdateKinematics(sc.robot, rec.cycles[7].q, &kin);
  double best = 1e9;
  for (int k = 0; k <= 2000; ++k) {
    best = std::min(best, (PointPosition(kin, 0, k / 2000.0) - Vec3(0.05, 0, 0.1)).norm());
  }
  EXPECT_NEAR(p.series[0].y[7], best, 2e-4);
  EXPECT_NEAR(p.series[1].y[7], (rec.cycles[7].target - Vec3(0.05, 0, 0.1)).norm(), 1e-12);
}

TEST(Figures, StrainsAreSignedFractionsOfTheLimit) {
  const Scenario sc = LoadScenario("e-prototype-line");
  const PlotSpec p = MakeFigure(MakeRecording(), sc.robot, Figure::kStrains);
  ASSERT_EQ(p.series.size(), 3u);
  EXPECT_NEAR(p.series[0].y[5], -0.15 / 0.3, 1e-12);  // l = L (1 - 0.15), zeta = 0.3
  ASSERT_EQ(p.references.size(), 2u);
}

TEST(Figures, DecimatesLongRecordings) {
  const Scenario sc = LoadScenario("e-prototype-line");
  Recording rec = MakeRecording();
  while (rec.cycles.size() < 5000) rec.cycles.push_back(rec.cycles.back());
  const PlotSpec p = MakeFigure(rec, sc.robot, Figure::kTip, 1000);
  EXPECT_LE(p.series[0].x.size(), 1000u);
  EXPECT_GE(p.series[0].x.size(), 900u);
}

TEST(NiceTicks, CoverTheRangeWithRoundSteps) {
  const auto t = NiceTicks(0.0213, 0.0397, 6);
  ASSERT_GE(t.size(), 3u);
  EXPECT_GE(t.front(), 0.0213 - 1e-12);
  EXPECT_LE(t.back(), 0.0397 + 1e-12);
  const double step = t[1] - t[0];
  for (size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], step, 1e-12);
  const double mant = step / std::pow(10, std::floor(std::log10(step)));
  EXPECT_TRUE(std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 ||
              std::abs(mant - 2.5) < 1e-9 || std::abs(mant - 5) < 1e-9);
  EXPECT_TRUE(NiceTicks(1, 1).empty());
}

}  // namespace
}  // namespace tendril
