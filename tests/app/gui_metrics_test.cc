// The Metrics window's time plots: each obstacle's clearance history stays with its obstacle.
#include "app/gui/gui_metrics.h"

#include <gtest/gtest.h>

namespace tendril::app {
namespace {

Snapshot At(double t, const std::vector<int>& ids, const std::vector<double>& clearance_m) {
  Snapshot s;
  s.time_s = t;
  for (int id : ids) {
    WorldObstacle o;
    o.id = id;
    s.obstacles.push_back(o);
  }
  s.obstacle_clearance = clearance_m;
  return s;
}

TEST(TimePlots, AClearanceHistoryStaysWithItsObstacleWhenAnEarlierOneIsRemoved) {
  TimePlots p;
  // Obstacle 0 at 10 mm, obstacle 1 at 20 mm, obstacle 2 at 30 mm for 5 samples.
  for (int k = 0; k < 5; ++k) p.Push(At(0.1 * k, {0, 1, 2}, {0.010, 0.020, 0.030}), 1);
  // Obstacle 0 removed: the list is now [1, 2].
  p.Push(At(0.5, {1, 2}, {0.021, 0.031}), 1);
  ASSERT_EQ(p.clearance().size(), 2u);
  const TimePlots::Series& one = p.clearance()[0];
  const TimePlots::Series& two = p.clearance()[1];
  EXPECT_EQ(one.obstacle_id, 1);
  EXPECT_EQ(two.obstacle_id, 2);
  EXPECT_EQ(one.label, "obstacle 2 [mm]");
  ASSERT_EQ(p.count(), 6);
  for (int k = 0; k < 5; ++k) {
    EXPECT_FLOAT_EQ(p.Sample(one, k), 20.0f) << k;  // its own past, not obstacle 0's 10 mm
    EXPECT_FLOAT_EQ(p.Sample(two, k), 30.0f) << k;
  }
  EXPECT_FLOAT_EQ(p.Sample(one, 5), 21.0f);
  EXPECT_FLOAT_EQ(p.Sample(two, 5), 31.0f);
  // A new obstacle (id 3) starts a history of its own, named when it has a name.
  Snapshot s = At(0.6, {1, 2, 3}, {0.022, 0.032, 0.005});
  s.obstacles[2].name = "door";
  p.Push(s, 1);
  ASSERT_EQ(p.clearance().size(), 3u);
  EXPECT_EQ(p.clearance()[2].label, "'door' [mm]");
  EXPECT_FLOAT_EQ(p.Sample(p.clearance()[2], 6), 5.0f);
  EXPECT_FLOAT_EQ(p.Sample(p.clearance()[0], 4), 20.0f);
}

}  // namespace
}  // namespace tendril::app
