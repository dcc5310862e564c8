// End to end under Xvfb: a recorded GUI session in which a box (added from the panel) and a
// mesh (tube-reach's tube) are dragged with real X events, replayed in the replay window paused
// at the session's times: the replay draws every obstacle where the session's dump had it, pose
// for pose, and its screenshot shows each at the pixel its pose projects to
// (docs/CONVENTIONS.md, Recordings: record type 11).
#include <filesystem>

#include "tests/e2e/gui_e2e_fixture.h"

namespace tendril::app {
namespace {

using namespace e2e;
using namespace std::chrono_literals;

// Pixels of `img` that are `is` within the disc the ball (`center`, `radius`) projects to.
int InDisc(const render::Image& img, const ViewProjection& vp, const Vec3& center, double radius,
           const std::function<bool(const uint8_t*)>& is) {
  const std::optional<Vec2> c = ProjectToPixel(vp, center);
  const Vec3 right = vp.view.block<1, 3>(0, 0).transpose();
  const std::optional<Vec2> edge = ProjectToPixel(vp, center + radius * right);
  if (!c || !edge) return 0;
  const double r = (*edge - *c).norm();
  int n = 0;
  for (int y = std::max(0, static_cast<int>(c->y() - r));
       y < std::min<double>(img.height, c->y() + r); ++y) {
    for (int x = std::max(0, static_cast<int>(c->x() - r));
         x < std::min<double>(img.width, c->x() + r); ++x) {
      if ((Vec2(x, y) - *c).norm() <= r && is(img.At(x, y))) ++n;
    }
  }
  return n;
}

struct Moment {
  YAML::Node state;  // the session's dump
  render::Image shot;
};

TEST_F(GuiE2eTest, ADraggedBoxAndMeshReplayWhereTheSessionHadThem) {
  const std::string state = dir_ + "/state.json";
  const std::string record = dir_ + "/session.trec";
  const std::string shots = dir_ + "/shots";
  std::filesystem::create_directories(shots);
  const std::string win =
      StartApp({"gui", "--scenario", "tube-reach", "--dump-state", state, "--record", record,
                "--screenshot-dir", shots, "--size", "1280x800"},
               state, dir_ + "/app.log");
  ASSERT_FALSE(win.empty()) << "no window; see " << dir_;
  Xdo("key 1");  // front view

  // A box from the panel (the Planner section folded so that the World section is in view).
  YAML::Node s;
  ASSERT_TRUE(
      WaitUntil([&] { return (s = ReadState(state)) && WidgetCenter(s, "planner-header"); }, 10s));
  Click(win, *WidgetCenter(s, "planner-header"));
  ASSERT_TRUE(WaitUntil([&] { return (s = ReadState(state)) && WidgetCenter(s, "add-box"); }, 10s))
      << "no add-box button; log in " << dir_;
  std::this_thread::sleep_for(600ms);  // a dump with the folded layout
  s = ReadState(state);
  Click(win, *WidgetCenter(s, "add-box"));
  ASSERT_TRUE(WaitUntil(
      [&] {
        s = ReadState(state);
        return s && s["obstacles"].size() == 2 &&
               s["obstacles"][1]["kind"].as<std::string>() == "box";
      },
      10s))
      << "no box added; log in " << dir_;

  // Drags one obstacle by its ball, and waits for the dump that shows the drop `n`, then for a
  // screenshot of that world (F12): the moment to compare.
  auto drag = [&](int index, const Vec2& by, size_t n) -> std::optional<Moment> {
    Xdo("mousemove 3 3");
    std::this_thread::sleep_for(700ms);
    s = ReadState(state);
    const ViewProjection vp = ViewOf(s);
    const Vec3 ball = V3(s["obstacles"][index]["pick_center"]);
    const Vec2 press = *ProjectToPixel(vp, ball);
    Drag(win, press, press + by);
    if (!WaitUntil(
            [&] {
              s = ReadState(state);
              return s && s["drops"] && s["drops"].size() == n;
            },
            10s)) {
      return std::nullopt;
    }
    Xdo("mousemove 3 3");
    std::this_thread::sleep_for(500ms);
    const size_t shots_before = ReadState(state)["screenshots"].size();
    Xdo("key F12");
    Moment m;
    if (!WaitUntil(
            [&] {
              m.state = ReadState(state);
              return m.state && m.state["screenshots"].size() == shots_before + 1;
            },
            10s)) {
      return std::nullopt;
    }
    std::string error;
    if (!ReadPng(m.state["screenshots"][shots_before].as<std::string>(), &m.shot, &error)) {
      ADD_FAILURE() << error;
      return std::nullopt;
    }
    return m;
  };
  const std::optional<Moment> box_moved = drag(1, Vec2(90, -40), 1);
  ASSERT_TRUE(box_moved) << "the box's drop or its screenshot did not come; log in " << dir_;
  const std::optional<Moment> tube_moved = drag(0, Vec2(-80, 50), 2);
  ASSERT_TRUE(tube_moved) << "the tube's drop or its screenshot did not come; log in " << dir_;
  std::this_thread::sleep_for(800ms);
  Xdo("key ctrl+q");
  ASSERT_EQ(WaitExit(app_, 20s), 0) << "the GUI did not quit; log in " << dir_;
  app_ = -1;

  const Recording rec = LoadRecording(record);
  ASSERT_FALSE(rec.tables.empty()) << "no obstacle table in the recording";
  int shot_index = 0;
  for (const Moment* m : {&*box_moved, &*tube_moved}) {
    SCOPED_TRACE("at t = " + m->state["time_s"].as<std::string>());
    const double t = m->state["time_s"].as<double>();
    // The recorded cycle of the dump's time, and the replay window paused on it.
    size_t cycle = 0;
    while (cycle + 1 < rec.cycles.size() && rec.cycles[cycle + 1].time <= t + 1e-9) ++cycle;
    ASSERT_LT(std::abs(rec.cycles[cycle].time - t), 2e-3) << "no recorded cycle near the dump";
    const std::string replay_state = dir_ + "/replay" + std::to_string(shot_index) + ".json";
    const std::string replay_shot = dir_ + "/replay" + std::to_string(shot_index) + ".png";
    ++shot_index;
    char at[32];
    std::snprintf(at, sizeof at, "%.6f", (static_cast<double>(cycle) + 0.25) * rec.header.dt);
    app_ = Spawn(
        {TENDRIL_BINARY, "replay", record, "--paused", "--at", at, "--dump-state", replay_state,
         "--size", "1280x800", "--screenshot-at", "1.5:" + replay_shot, "--quit-after", "3"},
        {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
        replay_state + ".log");
    ASSERT_EQ(WaitExit(app_, 30s), 0) << "the replay did not end; log in " << dir_;
    app_ = -1;
    const YAML::Node r = ReadState(replay_state);
    ASSERT_TRUE(r && r["obstacles"]) << "no replay dump; log in " << dir_;
    EXPECT_EQ(r["cycle"].as<size_t>(), cycle);

    // Pose for pose: each obstacle by id, kind, centre and orientation.
    const YAML::Node live = m->state["obstacles"];
    const YAML::Node drawn = r["obstacles"];
    ASSERT_EQ(drawn.size(), live.size());
    render::Image replayed;
    std::string error;
    ASSERT_TRUE(ReadPng(replay_shot, &replayed, &error)) << error;
    const ViewProjection rvp = ViewOf(r), gvp = ViewOf(m->state);
    ASSERT_EQ(rvp.width, replayed.width);
    for (size_t b = 0; b < live.size(); ++b) {
      SCOPED_TRACE("obstacle " + std::to_string(b));
      EXPECT_EQ(drawn[b]["id"].as<int>(), live[b]["id"].as<int>());
      EXPECT_EQ(drawn[b]["kind"].as<std::string>(), live[b]["kind"].as<std::string>());
      const Vec3 c = V3(drawn[b]["center"]), lc = V3(live[b]["center"]);
      EXPECT_LT((c - lc).norm(), 1e-8) << c.transpose() << " vs " << lc.transpose();
      EXPECT_LT((V3(drawn[b]["rpy"]) - V3(live[b]["rpy"])).norm(), 1e-8);
      EXPECT_NEAR(drawn[b]["scale"].as<double>(), live[b]["scale"].as<double>(), 1e-12);
      // Pixels: inside the disc its pick ball (rigid with the pose) projects to, each picture
      // shows it: the replay in the obstacles' red, the session in red or, for the one selected,
      // the selection's amber (the arm may stand in front of the middle of the tube).
      const Vec3 ball = V3(live[b]["pick_center"]) - lc + c;
      const double radius = live[b]["pick_radius"].as<double>();
      EXPECT_GT(InDisc(replayed, rvp, ball, radius, ObstacleRed), 40) << "the replay lacks it";
      EXPECT_GT(InDisc(m->shot, gvp, V3(live[b]["pick_center"]), radius,
                       [](const uint8_t* p) { return ObstacleRed(p) || SelectedAmber(p); }),
                40)
          << "the session lacks it";
    }
  }
  // The two moments differ where the drags did: the box first, then the tube.
  const auto center = [](const Moment& m, int b) { return V3(m.state["obstacles"][b]["center"]); };
  EXPECT_GT((center(*tube_moved, 0) - center(*box_moved, 0)).norm(), 5e-3);
  EXPECT_LT((center(*tube_moved, 1) - center(*box_moved, 1)).norm(), 1e-9);
}

}  // namespace
}  // namespace tendril::app
