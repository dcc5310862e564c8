// Which of a guide path's waypoints become ghost arms (app/scene AddGuideGhosts, the worker's
// GuideView::GhostWaypoint), and the snapshot's and a recording's path as scene inputs.
#include <gtest/gtest.h>

#include "app/gui/gui_panels.h"
#include "app/gui/gui_scene.h"
#include "app/scene/scene_builder.h"
#include "app/worker/worker_types.h"
#include "core/guide/ghost_waypoints.h"

namespace tendril::app {
namespace {

// Waypoint i: every entry i, so that a ghost names its waypoint.
std::vector<VecQ> Waypoints(int n) {
  std::vector<VecQ> w;
  for (int i = 0; i < n; ++i) w.push_back(VecQ::Constant(15, i));
  return w;
}

TEST(GuideScene, GhostsAreEvenlySpacedAfterTheStartAndEndAtTheGoal) {
  SceneInputs in;
  AddGuideGhosts(Waypoints(101), &in);
  ASSERT_EQ(in.guide_ghosts.size(), static_cast<size_t>(kGuideGhosts));
  const int want[] = {25, 50, 75, 100};
  int worker[GuideView::kMaxGhosts];
  ASSERT_EQ(GhostWaypoints(101, GuideView::kMaxGhosts, worker), GuideView::kMaxGhosts);
  for (int k = 0; k < kGuideGhosts; ++k) {
    EXPECT_EQ(in.guide_ghosts[k][0], want[k]);
    // The worker picks the same waypoints for the GUI's snapshots.
    EXPECT_EQ(worker[k], want[k]);
  }
  // A short path: no waypoint twice, the goal last; a single waypoint: nothing to show.
  SceneInputs short_path;
  AddGuideGhosts(Waypoints(3), &short_path);
  ASSERT_EQ(short_path.guide_ghosts.size(), 2u);
  EXPECT_EQ(short_path.guide_ghosts[0][0], 1);
  EXPECT_EQ(short_path.guide_ghosts[1][0], 2);
  SceneInputs single;
  AddGuideGhosts(Waypoints(1), &single);
  EXPECT_TRUE(single.guide_ghosts.empty());
}

TEST(GuideScene, TheSnapshotsPathIsDrawnOnlyWhileFollowingAndWithItsToggle) {
  GuideView g;
  g.tip_points = 3;
  g.tip_curve[0] = Vec3(0, 0, 0.3);
  g.tip_curve[1] = Vec3(0.01, 0, 0.31);
  g.tip_curve[2] = Vec3(0.02, 0, 0.3);
  g.ghosts = 2;
  g.ghost_q[0] = VecQ::Zero(15);
  g.ghost_q[1] = VecQ::Ones(15);
  SceneInputs in;
  AddSnapshotGuide(g, &in);
  EXPECT_TRUE(in.guide_tip_curve.empty()) << "drawn without a path in effect";
  g.following = true;
  AddSnapshotGuide(g, &in);
  ASSERT_EQ(in.guide_tip_curve.size(), 3u);
  EXPECT_EQ(in.guide_tip_curve[2], g.tip_curve[2]);
  ASSERT_EQ(in.guide_ghosts.size(), 2u);
  EXPECT_EQ(in.guide_ghosts[1], g.ghost_q[1]);

  Snapshot s;
  s.guide = g;
  VisToggles vis;
  WorldEdit world;
  EXPECT_EQ(GuiSceneInputs(s, world, vis).guide_tip_curve.size(), 3u);
  vis.guide_path = false;
  EXPECT_TRUE(GuiSceneInputs(s, world, vis).guide_tip_curve.empty());
  EXPECT_TRUE(GuiSceneInputs(s, world, vis).guide_ghosts.empty());
}

// A recording's path in effect at a cycle, within its part, as scene inputs.
TEST(GuideScene, ARecordingsPathInEffectBecomesTheScenesPath) {
  Recording rec;
  rec.scenarios.resize(2);
  rec.scenarios[1].first_cycle = 30;
  rec.cycles.resize(40);
  RecordedGuidePath p;
  p.first_cycle = 10;
  p.waypoints = Waypoints(9);
  for (int i = 0; i < 9; ++i) p.tip_curve.push_back(Vec3(0, 0, 0.01 * i));
  rec.guide_paths.push_back(p);
  RecordedGuidePath none;
  none.first_cycle = 20;
  rec.guide_paths.push_back(none);
  SceneInputs in;
  AddRecordedGuide(rec, 9, &in);
  EXPECT_TRUE(in.guide_tip_curve.empty());
  AddRecordedGuide(rec, 15, &in);
  EXPECT_EQ(in.guide_tip_curve.size(), 9u);
  EXPECT_EQ(in.guide_ghosts.size(), 4u);
  AddRecordedGuide(rec, 25, &in);  // "no path" from cycle 20 on
  EXPECT_TRUE(in.guide_tip_curve.empty());
  EXPECT_TRUE(in.guide_ghosts.empty());
  // A path of the first part is not drawn in the second.
  rec.guide_paths.pop_back();
  AddRecordedGuide(rec, 35, &in);
  EXPECT_TRUE(in.guide_tip_curve.empty());
  AddRecordedGuide(rec, 29, &in);
  EXPECT_EQ(in.guide_tip_curve.size(), 9u);
}

}  // namespace
}  // namespace tendril::app
