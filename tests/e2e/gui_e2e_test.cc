// End to end under Xvfb: the real binary, real X events through GLFW (xdotool), and the app's
// own session record (--dump-state). Drags obstacle 0 of A1 next to the arm, checks that it
// ended where the drop pixel projects back to, and that the planner reacted.
#include "tests/e2e/gui_e2e_fixture.h"

namespace tendril::app {
namespace {

using namespace e2e;
using namespace std::chrono_literals;

TEST_F(GuiE2eTest, DragObstacleWithRealXEvents) {
  const std::string state = dir_ + "/state.json";
  const std::string record = dir_ + "/session.trec";
  app_ = Spawn({TENDRIL_BINARY, "gui", "--scenario", "a1-moving-obstacles", "--dump-state", state,
                "--record", record, "--size", "1280x800"},
               {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
               dir_ + "/app.log");
  ASSERT_TRUE(WaitUntil([&] { return Exists(state); }, 30s)) << "no state dump; see " << dir_;
  const std::string win = XdoOut("search --sync --name Tendril");
  ASSERT_FALSE(win.empty()) << "no Tendril window on " << display_;
  Xdo("mousemove 640 780");  // over the window (keyboard focus follows the pointer)
  Xdo("windowfocus --sync " + win);

  // Front view (key 1) and pause (key p), so the obstacle holds still while we aim.
  Xdo("key 1");
  Xdo("key p");
  YAML::Node s0;
  ASSERT_TRUE(WaitUntil(
      [&] {
        s0 = ReadState(state);
        return s0 && s0["paused"].as<bool>(false);
      },
      10s))
      << "the app did not pause; log in " << dir_;
  std::this_thread::sleep_for(700ms);  // a fresh record with the front view
  s0 = ReadState(state);
  const ViewProjection vp = ViewOf(s0);
  const Vec3 c0 = V3(s0["obstacles"][0]["center"]);
  const Vec3 tip0 = V3(s0["tip"]);
  const double t0 = s0["time_s"].as<double>();

  // Aim: the point of obstacle 0's view plane nearest the tip, 20 mm to the right on screen.
  const Vec3 f = ViewForward(vp);
  const Vec3 right = vp.view.block<1, 3>(0, 0).transpose();
  const Vec3 aim = tip0 - (tip0 - c0).dot(f) * f + 0.02 * right;
  const Vec2 press = *ProjectToPixel(vp, c0);
  const Vec2 drop = *ProjectToPixel(vp, aim);
  // Real X events: move, press, move in steps, release.
  Drag(win, press, drop);
  std::this_thread::sleep_for(700ms);
  const YAML::Node s1 = ReadState(state);
  ASSERT_TRUE(s1["drops"] && s1["drops"].size() >= 1) << "no drop recorded; log in " << dir_;

  // Resume; let the planner react for a while; quit with Ctrl+Q.
  Xdo("key p");
  // Watch the planner for two seconds: the strongest repulsion any record shows.
  double max_repulsion = 0;
  int max_active = 0;
  const auto watch_end = std::chrono::steady_clock::now() + 2000ms;
  while (std::chrono::steady_clock::now() < watch_end) {
    const YAML::Node r = ReadState(state);
    if (r && r["psp_repulsion_max_mps"]) {
      max_repulsion = std::max(max_repulsion, r["psp_repulsion_max_mps"].as<double>(0));
      max_active = std::max(max_active, r["active_repulsions"].as<int>(0));
    }
    std::this_thread::sleep_for(100ms);
  }
  Xdo("key ctrl+q");
  const int rc = WaitExit(app_, 15s);
  app_ = -1;
  EXPECT_EQ(rc, 0) << "log in " << dir_;
  const YAML::Node s2 = ReadState(state);
  ASSERT_TRUE(s2);

  // The drop: obstacle 0, at the pixel xdotool released, on the view plane through its start.
  const YAML::Node d = s1["drops"][0];
  EXPECT_EQ(d["kind"].as<std::string>(), "obstacle");
  EXPECT_EQ(d["index"].as<int>(), 0);
  EXPECT_EQ(d["obstacle_id"].as<int>(), 0);  // held by its stable id
  const Vec2 released(std::lround(drop.x()), std::lround(drop.y()));  // xdotool's whole pixels
  EXPECT_NEAR(d["drop_pixel"][0].as<double>(), released.x(), 1.0);
  EXPECT_NEAR(d["drop_pixel"][1].as<double>(), released.y(), 1.0);
  const Ray ray = PixelRay(vp, released);
  const std::optional<double> t = RayPlane(ray, c0, f);
  ASSERT_TRUE(t);
  const Vec3 expected = ray.At(*t);
  const Vec3 dropped = V3(d["center"]);
  EXPECT_LT((dropped - expected).norm(), 1.5e-3)
      << "dropped " << dropped.transpose() << " expected " << expected.transpose();
  // While paused the planner holds it there (time did not move between press and drop).
  EXPECT_NEAR(d["time_s"].as<double>(), t0, 1e-9);
  const Vec3 held = V3(s1["obstacles"][0]["center"]);
  EXPECT_LT((held - dropped).norm(), 1e-9);

  // After resuming, it moves on from the drop with its velocity, and the arm gets out of the way.
  const double t2 = s2["time_s"].as<double>();
  ASSERT_GT(t2, t0 + 0.5);
  const Vec3 v = V3(s2["obstacles"][0]["velocity"]);
  EXPECT_LT((V3(s2["obstacles"][0]["center"]) - (dropped + (t2 - t0) * v)).norm(), 1e-6);
  EXPECT_GT((V3(s2["tip"]) - tip0).norm(), 5e-4) << "the tip did not move away";
  EXPECT_GT(max_repulsion, 0.0) << "no PSP felt the dropped obstacle";
  EXPECT_GT(max_active, 0);

  // The session's recording holds the drag as an event and the obstacle where it was dropped.
  const Recording rec = LoadRecording(record);
  // One drag, two events: where it started and where it was dropped, not one per frame.
  int drags = 0, drops = 0;
  for (const RecordedEvent& e : rec.events) {
    drags += e.kind == EventKind::kDrag;
    drops += e.kind == EventKind::kObstacles;
  }
  EXPECT_EQ(drags, 1);
  EXPECT_EQ(drops, 1);
  ASSERT_FALSE(rec.cycles.empty());
  double best = 1e9;
  for (const RecordedCycle& c : rec.cycles) {
    if (std::abs(c.time - t0) < 0.0015 && !c.obstacles.empty()) {
      best = std::min(best, (c.obstacles[0].center - dropped).norm());
    }
  }
  EXPECT_LT(best, 1e-6) << "the recording does not show the obstacle at its drop";
}

// Obstacles of other kinds by the world's index (a mesh in tube-reach, a 10,000-point cloud in
// cloud-10k): drawn where the state dump says they are, and a drag of the one under the mouse
// moves it by the drag's displacement (its ball follows the cursor; it does not jump to its
// frame origin). Looks at the window's own screenshots (F12) before and after the drag.
TEST_F(GuiE2eTest, MeshAndPointSetAreDrawnAndDraggedWhereTheyAre) {
  for (const std::string scenario : {"tube-reach", "cloud-10k"}) {
    SCOPED_TRACE(scenario);
    const std::string state = dir_ + "/" + scenario + ".json";
    const std::string shots = dir_ + "/" + scenario;
    ASSERT_EQ(mkdir(shots.c_str(), 0755), 0);
    app_ = Spawn({TENDRIL_BINARY, "gui", "--scenario", scenario, "--dump-state", state,
                  "--screenshot-dir", shots, "--size", "1280x800", "--paused"},
                 {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
                 dir_ + "/" + scenario + ".log");
    ASSERT_TRUE(WaitUntil([&] { return Exists(state); }, 30s)) << "no state dump; see " << dir_;
    const std::string win = XdoOut("search --sync --name Tendril");
    ASSERT_FALSE(win.empty());
    const std::optional<YAML::Node> shot = FrontViewShot(win, state);
    ASSERT_TRUE(shot) << "no screenshot; log in " << dir_;
    const YAML::Node s0 = *shot;
    const ViewProjection vp = ViewOf(s0);
    const YAML::Node o0 = s0["obstacles"][0];
    const Vec3 c0 = V3(o0["center"]), ball0 = V3(o0["pick_center"]);
    render::Image before;
    std::string error;
    ASSERT_TRUE(ReadPng(s0["screenshots"][0].as<std::string>(), &before, &error)) << error;
    const Vec2 press = *ProjectToPixel(vp, ball0);
    if (scenario == "tube-reach") {  // the tube's wall in front of its middle
      EXPECT_TRUE(Near(before, press, ObstacleRed)) << "no tube at " << press.transpose();
    }
    int red = 0;
    for (int y = 0; y < before.height; ++y) {
      for (int x = 0; x < before.width; ++x) red += ObstacleRed(before.At(x, y));
    }
    EXPECT_GT(red, 500) << "obstacles not drawn";

    // Drag it 120 px right and 60 px down on its view plane (clear of the panels), in steps.
    const Vec2 drop = press + Vec2(120, 60);
    // A frame of 10k points takes most of a second on llvmpipe: let one see the last move
    // before the release, or the drop lands a step short.
    Drag(win, press, drop, 1500ms);
    std::this_thread::sleep_for(300ms);
    Xdo("key F12");
    // Where its ball should be: on the drop pixel's ray, in the view plane through its start.
    const Ray ray = PixelRay(vp, drop);
    const std::optional<double> t = RayPlane(ray, ball0, ViewForward(vp));
    ASSERT_TRUE(t);
    const Vec3 expected = ray.At(*t);
    // The dump shows the worker's world, which takes the drop a few frames later (10k points
    // draw slowly on llvmpipe): wait for it.
    YAML::Node s1;
    WaitUntil(
        [&] {
          s1 = ReadState(state);
          return s1 && s1["screenshots"].size() == 2 && s1["drops"] && s1["drops"].size() == 1 &&
                 (V3(s1["obstacles"][0]["pick_center"]) - expected).norm() < 1.5e-3;
        },
        10s);
    ASSERT_TRUE(s1 && s1["drops"] && s1["drops"].size() == 1) << "no drop; log in " << dir_;
    Xdo("key ctrl+q");
    EXPECT_EQ(WaitExit(app_, 15s), 0) << "log in " << dir_;
    app_ = -1;

    const YAML::Node d = s1["drops"][0];
    EXPECT_EQ(d["kind"].as<std::string>(), "obstacle");
    EXPECT_EQ(d["index"].as<int>(), 0);
    const YAML::Node o1 = s1["obstacles"][0];
    EXPECT_EQ(o1["kind"].as<std::string>(), o0["kind"].as<std::string>());
    const Vec3 c1 = V3(o1["center"]), ball1 = V3(o1["pick_center"]);
    EXPECT_LT((ball1 - expected).norm(), 1.5e-3) << "its ball is not under the drop";
    // Rigidly by the displacement: the frame origin moved exactly as the ball did (to the
    // dump's 9 significant digits, four numbers of ~0.3 m).
    EXPECT_LT(((c1 - c0) - (ball1 - ball0)).norm(), 4e-9);
    EXPECT_GT((ball1 - ball0).norm(), 5e-3);

    // Drawn where it went, in the selection's colour.
    render::Image after;
    ASSERT_TRUE(ReadPng(s1["screenshots"][1].as<std::string>(), &after, &error)) << error;
    if (scenario == "tube-reach") {
      EXPECT_TRUE(Near(after, *ProjectToPixel(vp, ball1), SelectedAmber))
          << "the dragged tube is not drawn at " << ProjectToPixel(vp, ball1)->transpose();
    }
    int amber = 0;
    for (int y = 0; y < after.height; ++y) {
      for (int x = 0; x < after.width; ++x) amber += SelectedAmber(after.At(x, y));
    }
    EXPECT_GT(amber, 300) << "the dragged obstacle is not drawn selected";
  }
}

// The Controls panel adds a box in front of the arm (clear of it), a drag moves it like any
// obstacle, and its Delete button removes that one: real clicks on the panel's widgets, found by
// the rectangles the state dump gives.
TEST_F(GuiE2eTest, AddDragAndDeleteABoxFromThePanel) {
  const std::string state = dir_ + "/state.json";
  app_ = Spawn({TENDRIL_BINARY, "gui", "--scenario", "a1-moving-obstacles", "--dump-state", state,
                "--size", "1280x800", "--paused"},
               {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
               dir_ + "/app.log");
  ASSERT_TRUE(WaitUntil([&] { return Exists(state); }, 30s)) << "no state dump; see " << dir_;
  const std::string win = XdoOut("search --sync --name Tendril");
  ASSERT_FALSE(win.empty());
  Xdo("mousemove 640 780");
  Xdo("windowfocus --sync " + win);
  Xdo("key 1");  // front view
  auto click = [&](const Vec2& p) { Click(win, p); };
  auto widget = &GuiE2eTest::WidgetCenter;

  // The Planner section folded, so that the World section's buttons are in view.
  YAML::Node s0;
  ASSERT_TRUE(
      WaitUntil([&] { return (s0 = ReadState(state)) && widget(s0, "planner-header"); }, 10s))
      << "no planner header in the dump; log in " << dir_;
  click(*widget(s0, "planner-header"));
  ASSERT_TRUE(WaitUntil([&] { return (s0 = ReadState(state)) && widget(s0, "add-box"); }, 10s))
      << "no add-box button on screen; log in " << dir_;
  std::this_thread::sleep_for(600ms);  // a dump with the folded layout and the front view
  s0 = ReadState(state);
  const size_t n0 = s0["obstacles"].size();
  ASSERT_GE(n0, 1u);

  click(*widget(s0, "add-box"));
  YAML::Node s1;
  ASSERT_TRUE(WaitUntil(
      [&] {
        s1 = ReadState(state);
        return s1 && s1["obstacles"].size() == n0 + 1 &&
               s1["obstacles"][n0]["kind"].as<std::string>() == "box" &&
               s1["obstacles"][n0]["clearance_m"];
      },
      10s))
      << "no box added; log in " << dir_;
  EXPECT_EQ(s1["panel_error"].as<std::string>(), "");
  const YAML::Node box = s1["obstacles"][n0];
  // In front of the arm (toward the camera), not on it: its exact clearance is positive.
  const ViewProjection vp = ViewOf(s1);
  const Vec3 tip = V3(s1["tip"]), eye = V3(s1["view"]["eye"]);
  const Vec3 ball0 = V3(box["pick_center"]), c0 = V3(box["center"]);
  EXPECT_GT(box["clearance_m"].as<double>(), 0.01);
  EXPECT_GT((ball0 - tip).dot(eye - tip), 0);

  // Drag it 100 px right and 50 px up on its view plane.
  const Vec2 press = *ProjectToPixel(vp, ball0);
  const Vec2 drop = press + Vec2(100, -50);
  Drag(win, press, drop);
  const Ray ray = PixelRay(vp, drop);
  const std::optional<double> t = RayPlane(ray, ball0, ViewForward(vp));
  ASSERT_TRUE(t);
  const Vec3 expected = ray.At(*t);
  YAML::Node s2;
  WaitUntil(
      [&] {
        s2 = ReadState(state);
        return s2 && s2["drops"] && s2["drops"].size() == 1 && s2["obstacles"].size() == n0 + 1 &&
               (V3(s2["obstacles"][n0]["pick_center"]) - expected).norm() < 1.5e-3;
      },
      10s);
  ASSERT_TRUE(s2 && s2["drops"] && s2["drops"].size() == 1) << "no drop; log in " << dir_;
  EXPECT_EQ(s2["drops"][0]["index"].as<int>(), static_cast<int>(n0));
  const Vec3 ball1 = V3(s2["obstacles"][n0]["pick_center"]);
  EXPECT_LT((ball1 - expected).norm(), 1.5e-3) << "the box is not under the drop";
  EXPECT_LT(((V3(s2["obstacles"][n0]["center"]) - c0) - (ball1 - ball0)).norm(), 1e-9);
  EXPECT_EQ(s2["obstacles"][n0]["kind"].as<std::string>(), "box");

  // Delete it with the panel's button (the dragged box is selected): the others stay.
  ASSERT_TRUE(
      WaitUntil([&] { return (s2 = ReadState(state)) && widget(s2, "delete-obstacle"); }, 10s))
      << "no Delete button; log in " << dir_;
  click(*widget(s2, "delete-obstacle"));
  YAML::Node s3;
  ASSERT_TRUE(WaitUntil(
      [&] {
        s3 = ReadState(state);
        return s3 && s3["obstacles"].size() == n0;
      },
      10s))
      << "the box was not deleted; log in " << dir_;
  for (size_t i = 0; i < n0; ++i) {
    EXPECT_EQ(s3["obstacles"][i]["kind"].as<std::string>(),
              s0["obstacles"][i]["kind"].as<std::string>());
    EXPECT_LT((V3(s3["obstacles"][i]["center"]) - V3(s0["obstacles"][i]["center"])).norm(), 1e-9);
  }
  Xdo("key ctrl+q");
  EXPECT_EQ(WaitExit(app_, 15s), 0) << "log in " << dir_;
  app_ = -1;
}

// A GUI session recorded with --record replays in the window: the playhead shows the recorded
// cycles bit for bit, steps and jumps to events with real key presses, and plays.
TEST_F(GuiE2eTest, RecordedGuiSessionReplaysOnATimeline) {
  const std::string record = dir_ + "/session.trec";
  const std::string gui_state = dir_ + "/gui.json";
  const std::vector<std::string> env = {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_,
                                        "ASAN_OPTIONS=detect_leaks=0"};
  // 1. A GUI session with two events from the keyboard: pause (p) and resume (p).
  app_ = Spawn({TENDRIL_BINARY, "gui", "--scenario", "a1-moving-obstacles", "--record", record,
                "--dump-state", gui_state, "--size", "1280x800"},
               env, dir_ + "/gui.log");
  ASSERT_TRUE(WaitUntil([&] { return Exists(gui_state); }, 30s)) << "no GUI; see " << dir_;
  std::string win = XdoOut("search --sync --name Tendril");
  ASSERT_FALSE(win.empty());
  Xdo("mousemove 640 400");
  Xdo("windowfocus --sync " + win);
  std::this_thread::sleep_for(1500ms);
  Xdo("key p");
  std::this_thread::sleep_for(500ms);
  Xdo("key p");
  std::this_thread::sleep_for(1000ms);
  Xdo("key ctrl+q");
  ASSERT_EQ(WaitExit(app_, 20s), 0) << "the GUI did not quit; log in " << dir_;
  app_ = -1;
  const Recording rec = LoadRecording(record);
  ASSERT_GT(rec.cycles.size(), 1200u) << "log in " << dir_;
  size_t pause_cycle = 0;
  for (const RecordedEvent& e : rec.events) {
    if (e.kind == EventKind::kPause) pause_cycle = e.cycle_index;
  }
  ASSERT_GT(pause_cycle, 0u) << "no pause event in the recording";
  // The planner re-run on the recorded inputs gives what it gave during the session, to the bit.
  const std::string verify = dir_ + "/verify.json";
  const int verify_rc = std::system(
      (std::string(TENDRIL_BINARY) + " replay " + record + " --verify > " + verify + " 2>&1")
          .c_str());
  EXPECT_EQ(WEXITSTATUS(verify_rc), 0) << "see " << verify;
  const YAML::Node v = ReadState(verify);
  EXPECT_EQ(v["mismatches"].as<long long>(-1), 0) << "see " << verify;
  EXPECT_EQ(v["cycles"].as<size_t>(0), rec.cycles.size());

  // 2. Replay it, paused at 0.5 s.
  const std::string state = dir_ + "/replay.json";
  const std::string shot = dir_ + "/replay.png";
  app_ = Spawn({TENDRIL_BINARY, "replay", record, "--paused", "--at", "0.5", "--dump-state", state,
                "--size", "1280x800", "--screenshot-at", "1.5:" + shot},
               env, dir_ + "/replay.log");
  auto state_at = [&](const std::function<bool(const YAML::Node&)>& pred, YAML::Node* out) {
    return WaitUntil(
        [&] {
          *out = ReadState(state);
          return *out && (*out)["cycle"] && pred(*out);
        },
        15s);
  };
  // The cycle under the playhead is the recorded one, bit for bit.
  auto expect_exact = [&](const YAML::Node& s) {
    const size_t i = s["cycle"].as<size_t>();
    ASSERT_LT(i, rec.cycles.size());
    const RecordedCycle& c = rec.cycles[i];
    EXPECT_EQ(s["time_s"].as<double>(), c.time);
    ASSERT_EQ(s["q"].size(), static_cast<size_t>(c.q.size()));
    for (int k = 0; k < c.q.size(); ++k) EXPECT_EQ(s["q"][k].as<double>(), c.q[k]) << k;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s["tip"][k].as<double>(), c.tip[k]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s["target"][k].as<double>(), c.target[k]);
  };
  const size_t start = static_cast<size_t>(std::llround(0.5 / rec.header.dt));
  YAML::Node s;
  ASSERT_TRUE(state_at([&](const YAML::Node& n) { return n["frames"].as<long long>() > 2; }, &s))
      << "no replay window; log in " << dir_;
  EXPECT_EQ(s["cycle"].as<size_t>(), start);
  EXPECT_FALSE(s["playing"].as<bool>());
  EXPECT_EQ(s["cycles"].as<size_t>(), rec.cycles.size());
  expect_exact(s);

  win = XdoOut("search --sync --name 'Tendril replay'");
  ASSERT_FALSE(win.empty());
  Xdo("mousemove 640 300");  // over the 3-D view, not a panel
  Xdo("windowfocus --sync " + win);
  // Three single steps forward, one back.
  for (int i = 0; i < 3; ++i) {
    Xdo("key Right");
    std::this_thread::sleep_for(150ms);
  }
  Xdo("key Left");
  ASSERT_TRUE(
      state_at([&](const YAML::Node& n) { return n["cycle"].as<size_t>() == start + 2; }, &s))
      << "steps did not land on cycle " << start + 2 << "; at " << s["cycle"].as<size_t>(0);
  expect_exact(s);
  // The next event after 0.5 s is the pause.
  size_t next_event = rec.cycles.size() - 1;
  for (const RecordedEvent& e : rec.events) {
    if (e.cycle_index > start + 2) next_event = std::min(next_event, e.cycle_index);
  }
  Xdo("key Next");
  ASSERT_TRUE(
      state_at([&](const YAML::Node& n) { return n["cycle"].as<size_t>() == next_event; }, &s))
      << "Page Down did not jump to the event at cycle " << next_event;
  expect_exact(s);
  // No cycles run while paused: pause and resume share the cycle; the later one is current.
  EXPECT_EQ(next_event, pause_cycle);
  EXPECT_EQ(s["event"].as<std::string>(""), "resume") << s["event"];
  // Play: the playhead moves on, still on recorded cycles; End and Home.
  Xdo("key space");
  ASSERT_TRUE(state_at(
      [&](const YAML::Node& n) {
        return n["playing"].as<bool>() && n["cycle"].as<size_t>() > next_event + 50;
      },
      &s))
      << "playing did not advance";
  expect_exact(s);
  Xdo("key space");
  Xdo("key End");
  ASSERT_TRUE(state_at(
      [&](const YAML::Node& n) {
        return !n["playing"].as<bool>() && n["cycle"].as<size_t>() == rec.cycles.size() - 1;
      },
      &s));
  expect_exact(s);
  Xdo("key Home");
  ASSERT_TRUE(state_at([&](const YAML::Node& n) { return n["cycle"].as<size_t>() == 0; }, &s));
  expect_exact(s);
  // A click on the scrub bar a quarter along goes there (the slider's grab is a few pixels
  // wide, hence the tolerance).
  const YAML::Node bar = s["scrub_bar"];
  const double x0 = bar[0].as<double>(), y0 = bar[1].as<double>(), x1 = bar[2].as<double>(),
               y1 = bar[3].as<double>();
  ASSERT_GT(x1 - x0, 200) << "no scrub bar in the dump";
  const int cx = static_cast<int>(x0 + 0.25 * (x1 - x0)), cy = static_cast<int>((y0 + y1) / 2);
  Xdo("mousemove --window " + win + " " + std::to_string(cx) + " " + std::to_string(cy));
  std::this_thread::sleep_for(200ms);
  Xdo("click 1");
  const double quarter = 0.25 * static_cast<double>(rec.cycles.size());
  ASSERT_TRUE(state_at(
      [&](const YAML::Node& n) {
        return std::abs(n["cycle"].as<double>() - quarter) < 0.03 * rec.cycles.size();
      },
      &s))
      << "the click did not scrub to a quarter; at cycle " << s["cycle"].as<size_t>(0) << " of "
      << rec.cycles.size();
  expect_exact(s);

  // The screenshot shows the arm over the timeline: not blank, the panel's dark and the
  // arm's colours both present.
  ASSERT_TRUE(WaitUntil([&] { return Exists(shot); }, 10s)) << "no screenshot";
  Xdo("key ctrl+q");
  EXPECT_EQ(WaitExit(app_, 20s), 0) << "the replay did not quit; log in " << dir_;
  app_ = -1;
  render::Image img;
  std::string error;
  ASSERT_TRUE(ReadPng(shot, &img, &error)) << error;
  ASSERT_EQ(img.width, 1280);
  int distinct = 0;
  std::vector<bool> seen(1 << 12, false);
  for (int i = 0; i < img.width * img.height; ++i) {
    const uint8_t* p = &img.rgba[4 * i];
    const int key = (p[0] >> 4) << 8 | (p[1] >> 4) << 4 | (p[2] >> 4);
    if (!seen[key]) seen[key] = true, ++distinct;
  }
  EXPECT_GT(distinct, 40) << "the replay screenshot is nearly flat";
}

// The guide's tip path as drawn (scene_builder.cc AddGuidePath: purple, shaded): blue over red
// over green, unlike the obstacles (red), the arm's segments, the PSP arrows (magenta, red over
// blue) and the panels (blue over green).
bool GuidePurple(const uint8_t* p) {
  return p[2] > 110 && p[2] > 1.15 * p[0] && p[0] > 0.45 * p[2] && p[0] > 1.8 * p[1];
}
int CountPixels(const render::Image& img, const std::function<bool(const uint8_t*)>& is) {
  int n = 0;
  for (int i = 0; i < img.width * img.height; ++i) n += is(&img.rgba[4 * i]);
  return n;
}

// A guided scene (guide: global, whole-body mode): the target is dragged with real X events from
// the tip to a point behind an obstacle. The worker's guide thread plans, the path appears in
// the view (tip curve and ghost arms), the arm follows it to the target without contact, and the
// session's recording re-plans to the bit (its carrots are in it) and holds the path.
TEST_F(GuiE2eTest, GuidedReachBehindAnObstacleAfterATargetDrag) {
  const std::string scenario = dir_ + "/guided-drag.yaml";
  {
    std::ofstream f(scenario);
    f << "name: guided-drag\nrobot: paper-sim\n"
         "planner: {method: pf, k: 5.0, eta: 3.0e-7, rho0: 0.025, sigma: 0.04167, mu: 0.25,\n"
         "  psp_per_segment: 3, distance_from: surface, psp_mode: closest,\n"
         "  slowdown: {clearance: 0.02, min_scale: 0.1}, escape: none,\n"
         "  limit_nullspace_below: 0.8, guide: global}\n"
         "sim: {dt: 0.001, duration: 60.0, seed: 1}\n"
         "initial:\n  base: [0, 0, 0, 0, 0, 0]\n"
         "  tendons: [[0.11895, 0.12035, 0.1207], [0.12, 0.11951, 0.12049],"
         " [0.11965, 0.12021, 0.12014]]\n"
         "target: {at_tip: true}\n"
         "obstacles:\n  - {center: [0.07, 0.0119, 0.345], radius: 0.015}\n";
  }
  const std::string state = dir_ + "/state.json";
  const std::string record = dir_ + "/guided.trec";
  app_ = Spawn(
      {TENDRIL_BINARY, "gui", "--scenario", scenario, "--paused", "--slice", "none", "--dump-state",
       state, "--record", record, "--screenshot-dir", dir_, "--size", "1280x800"},
      {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
      dir_ + "/app.log");
  ASSERT_TRUE(WaitUntil([&] { return Exists(state); }, 30s)) << "no state dump; see " << dir_;
  const std::string win = XdoOut("search --sync --name Tendril");
  ASSERT_FALSE(win.empty());
  // Front view: looking along +y, the drag moves the target in x and z.
  const std::optional<YAML::Node> front = FrontViewShot(win, state);
  ASSERT_TRUE(front) << "no screenshot; log in " << dir_;
  const YAML::Node s0 = *front;
  const ViewProjection vp = ViewOf(s0);
  const Vec3 target0 = V3(s0["target"]["position"]);
  // Behind the obstacle as seen from the tip, on the view plane through the target.
  const Vec3 f = ViewForward(vp);
  const Vec3 goal(0.11, 0.0119, 0.32);
  const Vec3 aim = goal - (goal - target0).dot(f) * f;
  const Vec2 press = *ProjectToPixel(vp, target0), drop = *ProjectToPixel(vp, aim);
  Drag(win, press, drop);
  YAML::Node s1;
  ASSERT_TRUE(WaitUntil(
      [&] {
        s1 = ReadState(state);
        return s1 && s1["drops"] && s1["drops"].size() == 1;
      },
      10s))
      << "no drop; log in " << dir_;
  EXPECT_EQ(s1["drops"][0]["kind"].as<std::string>(), "target");
  MoveTo(win, Vec2(3, 3));
  Xdo("key p");  // run
  // The guide plans, the arm follows its path to the target.
  YAML::Node s2;
  const bool reached = WaitUntil(
      [&] {
        s2 = ReadState(state);
        return s2 && s2["guide"] && s2["guide"]["plans"].as<int>(0) > 0 &&
               s2["guide"]["following"].as<bool>(false) && s2["tip_error_m"].as<double>(1) <= 0.005;
      },
      15s);
  Xdo("key F12");
  YAML::Node s3;
  WaitUntil(
      [&] {
        s3 = ReadState(state);
        return s3 && s3["screenshots"] && s3["screenshots"].size() == 2;
      },
      10s);
  Xdo("key ctrl+q");
  EXPECT_EQ(WaitExit(app_, 20s), 0) << "log in " << dir_;
  app_ = -1;
  ASSERT_TRUE(reached) << "not reached: tip error " << s2["tip_error_m"] << ", guide "
                       << s2["guide"] << "; log in " << dir_;
  EXPECT_LT((V3(s2["target"]["position"]) - aim).norm(), 2e-3) << "the target is not at the drop";
  EXPECT_GT(s2["guide"]["tip_points"].as<int>(), 1);
  EXPECT_GT(s2["guide"]["ghosts"].as<int>(), 0);
  EXPECT_GT(s2["run_min_clearance_m"].as<double>(), 0.0) << "the arm touched the obstacle";
  EXPECT_EQ(s2["collisions"].as<long long>(), 0);

  // The path is drawn: the guide's purple appears in the picture once there is a path.
  ASSERT_TRUE(s3 && s3["screenshots"].size() == 2) << "no second screenshot; log in " << dir_;
  render::Image before, after;
  std::string error;
  ASSERT_TRUE(ReadPng(s3["screenshots"][0].as<std::string>(), &before, &error)) << error;
  ASSERT_TRUE(ReadPng(s3["screenshots"][1].as<std::string>(), &after, &error)) << error;
  EXPECT_GT(CountPixels(after, GuidePurple), CountPixels(before, GuidePurple) + 150)
      << "no guide path in " << s3["screenshots"][1];

  // The recording holds the path and the carrots: the guided session re-plans to the bit.
  const Recording rec = LoadRecording(record);
  EXPECT_FALSE(rec.guide_paths.empty());
  EXPECT_FALSE(rec.carrots.empty());
  const std::string verify = dir_ + "/verify.json";
  const int verify_rc = std::system(
      (std::string(TENDRIL_BINARY) + " replay " + record + " --verify > " + verify + " 2>&1")
          .c_str());
  EXPECT_EQ(WEXITSTATUS(verify_rc), 0) << "see " << verify;
  EXPECT_EQ(ReadState(verify)["mismatches"].as<long long>(-1), 0) << "see " << verify;

  // The replay draws the path in effect at the playhead (its last cycle: the arm at the target).
  const std::string replay_state = dir_ + "/replay.json", shot = dir_ + "/replay.png";
  const double end_s = rec.cycles.back().time;
  app_ =
      Spawn({TENDRIL_BINARY, "replay", record, "--paused", "--at", std::to_string(end_s),
             "--dump-state", replay_state, "--size", "1280x800", "--screenshot-at", "1.0:" + shot},
            {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
            dir_ + "/replay.log");
  YAML::Node r;
  EXPECT_TRUE(WaitUntil(
      [&] {
        r = ReadState(replay_state);
        return Exists(shot) && r && r["frames"].as<long long>(0) > 2;
      },
      20s))
      << "no replay screenshot; log in " << dir_;
  const std::string replay_win = XdoOut("search --sync --name 'Tendril replay'");
  Xdo("mousemove 640 300");
  Xdo("windowfocus --sync " + replay_win);
  Xdo("key ctrl+q");
  EXPECT_EQ(WaitExit(app_, 20s), 0) << "the replay did not quit; log in " << dir_;
  app_ = -1;
  EXPECT_GT(r["guide_waypoints"].as<int>(0), 1) << "no guide path at the replay's playhead";
  render::Image replayed;
  ASSERT_TRUE(ReadPng(shot, &replayed, &error)) << error;
  EXPECT_GT(CountPixels(replayed, GuidePurple), 150) << "no guide path drawn in " << shot;
}

// The Plant panel with the prototype's devices (`tendril emulate` on ptys, as with real ones):
// it shows the links' counts and ages, and when a drive faults it opens and says which fault
// held the system, what the drive said, when, and how to re-arm; the screenshot shows it.
TEST_F(GuiE2eTest, PlantPanelShowsTheLinkAndWhyItHolds) {
  // The fault comes 12 s after the emulators start: time for the GUI to start and be re-armed.
  const std::string emu_log = dir_ + "/emulate.log";
  emu_ = Spawn({TENDRIL_BINARY, "emulate", "prototype", "--scenario", "e-prototype-line",
                "--duration", "60", "--fault", "drive-fault@12"},
               {}, emu_log);
  const auto emu_start = std::chrono::steady_clock::now();
  // Its log names the ptys as a `tendril run` line: "... --tracker T --motors M".
  std::string tracker, motors;
  ASSERT_TRUE(WaitUntil(
      [&] {
        std::ifstream in(emu_log);
        for (std::string l; std::getline(in, l);) {
          std::istringstream words(l);
          for (std::string w; words >> w;) {
            if (w == "--tracker") words >> tracker;
            if (w == "--motors") words >> motors;
          }
        }
        return !motors.empty();
      },
      10s))
      << "tendril emulate named no ptys; see " << emu_log;
  const std::string state = dir_ + "/state.json";
  app_ = Spawn({TENDRIL_BINARY, "gui", "--scenario", "e-prototype-line", "--plant", "prototype",
                "--tracker", tracker, "--motors", motors, "--dump-state", state, "--screenshot-dir",
                dir_, "--size", "1280x800"},
               {"DISPLAY=" + display_, "XDG_CONFIG_HOME=" + dir_, "ASAN_OPTIONS=detect_leaks=0"},
               dir_ + "/app.log");
  YAML::Node s;
  auto state_is = [&](const std::function<bool(const YAML::Node&)>& pred,
                      std::chrono::milliseconds timeout) {
    return WaitUntil(
        [&] {
          s = ReadState(state);
          return s && s["link"] && pred(s);
        },
        timeout);
  };
  ASSERT_TRUE(state_is(
      [](const YAML::Node& n) {
        return n["plant"].as<std::string>() == "prototype" && n["holding"].as<bool>();
      },
      30s))
      << "no prototype plant; log in " << dir_;
  const std::string win = XdoOut("search --sync --name Tendril");
  ASSERT_FALSE(win.empty());
  Xdo("mousemove 640 400");
  Xdo("windowfocus --sync " + win);
  Xdo("key space");  // re-arm
  ASSERT_TRUE(state_is([](const YAML::Node& n) { return !n["holding"].as<bool>(); }, 10s))
      << "not re-armed; log in " << dir_;
  ASSERT_LT(std::chrono::steady_clock::now() - emu_start, 11s)
      << "the GUI was armed too late for the fault at 12 s";
  EXPECT_EQ(s["hold"]["fault"].as<std::string>(), "");
  ASSERT_TRUE(state_is([](const YAML::Node& n) { return n["holding"].as<bool>(); }, 25s))
      << "no HOLD after the drive fault; log in " << dir_;
  std::this_thread::sleep_for(1000ms);  // the panel opens with the HOLD; a fresh dump
  Xdo("key F12");
  ASSERT_TRUE(state_is([](const YAML::Node& n) { return n["screenshots"].size() > 0; }, 10s))
      << "no screenshot; log in " << dir_;
  const YAML::Node hold = s["hold"];
  // The drive fault, or on a loaded machine perhaps a drive timeout or tracker fault first.
  const std::string fault = hold["fault"].as<std::string>();
  EXPECT_TRUE(fault == "drive-fault" || fault == "drive-timeout" || fault.rfind("tracker-", 0) == 0)
      << hold;
  if (fault == "drive-fault") {
    EXPECT_NE(hold["detail"].as<std::string>().find("0x8611"), std::string::npos) << hold;
  }
  EXPECT_NE(hold["detail"].as<std::string>().find(fault[0] == 'd' ? "EPOS4 node" : "tracker"),
            std::string::npos)
      << hold;
  EXPECT_GT(hold["detected_s"].as<double>(), 0.0);
  EXPECT_LE(hold["detected_s"].as<double>(), s["time_s"].as<double>());
  EXPECT_NE(hold["rearm_hint"].as<std::string>().find("RE-ARM"), std::string::npos) << hold;
  const YAML::Node link = s["link"];
  EXPECT_GT(link["tracker_frames"].as<long long>(), 40);
  EXPECT_GE(link["tracker_frame_age_ms"].as<double>(), 0.0);
  EXPECT_GE(link["drive_state_age_ms"].as<double>(), 0.0);
  EXPECT_GT(link["drive_max_state_age_ms"].as<double>(), 0.0);
  EXPECT_GE(link["drive_late_replies"].as<long long>(), 0);
  const std::string shot = s["screenshots"][0].as<std::string>();
  Xdo("key ctrl+q");
  EXPECT_EQ(WaitExit(app_, 20s), 0) << "log in " << dir_;
  app_ = -1;

  // The panel's HOLD line is drawn in its own red (DrawHoldReason): present in the picture.
  render::Image img;
  std::string error;
  ASSERT_TRUE(ReadPng(shot, &img, &error)) << error;
  int red = 0;
  for (int i = 0; i < img.width * img.height; ++i) {
    const uint8_t* p = &img.rgba[4 * i];
    red += std::abs(p[0] - 255) <= 3 && std::abs(p[1] - 115) <= 3 && std::abs(p[2] - 102) <= 3;
  }
  EXPECT_GT(red, 20) << "no HOLD reason in " << shot;
}

}  // namespace
}  // namespace tendril::app
