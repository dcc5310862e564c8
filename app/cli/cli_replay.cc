// `tendril replay FILE`: the timeline window with a display; headless: --info, --screenshots
// DIR --every S, --verify.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

#include "app/cli/cli_parse.h"
#include "app/cli/commands.h"
#include "app/cli/recording_load.h"
#include "app/gui/gui_context.h"
#include "app/headless/headless_renderer.h"
#include "app/replay/gui_replay.h"
#include "app/replay/replay_timeline.h"
#include "app/scene/scene_builder.h"
#include "core/base/config_error.h"
#include "core/base/json_writer.h"
#include "core/loop/run_metrics.h"
#include "core/record/recorded_world.h"
#include "core/record/recording.h"
#include "core/record/replay_verify.h"
#include "core/world/scenario.h"
#include "platform/png_io.h"

namespace tendril::app {
namespace {

struct ReplayOptions {
  std::string file;
  bool info = false;
  std::string screenshots;
  double every = 1.0;
  std::string size = "1280x720";
  bool headless = false;  // never open the window
  bool verify = false;    // re-run the planner on the recorded inputs
  ReplayGuiOptions gui;   // the window's (with a display)
  bool no_vsync = false;
  std::string screenshot_at;  // S:FILE, for the window
};

bool HaveDisplay() {
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (wl && *wl);
}

// The device links' last recorded counts (docs/DEVICES.md, Timing): null for a simulated run.
void WriteLinkInfo(JsonWriter& w, const Recording& rec) {
  w.Field("link_records", rec.links.size());
  w.Key("link");
  if (rec.links.empty()) {
    w.Null();
    return;
  }
  const RecordedLink& l = rec.links.back();
  w.BeginObject().Field("at_s", l.time).Field("cycle", l.cycle_index);
  WriteLinkStatsFields(w, l.stats, /*recorded_only=*/true);
  w.EndObject();
}

void PrintInfo(const Recording& rec, const std::vector<Scenario>& scenarios) {
  // Simulated time: one step of its scenario's dt per cycle (the clock restarts at a load).
  double duration = 0;
  for (size_t p = 0; p < rec.scenarios.size(); ++p) {
    const size_t begin = std::min(rec.scenarios[p].first_cycle, rec.cycles.size());
    const size_t end = p + 1 < rec.scenarios.size()
                           ? std::min(rec.scenarios[p + 1].first_cycle, rec.cycles.size())
                           : rec.cycles.size();
    duration += static_cast<double>(end - begin) * scenarios[p].sim.dt;
  }
  JsonWriter w(std::cout);
  w.BeginObject();
  w.Field("version", static_cast<int>(rec.header.version));
  w.Field("robot", rec.header.robot).Field("scenario", rec.header.scenario);
  w.Field("planner", rec.header.planner).Field("build", rec.header.build);
  w.Field("cycles", rec.cycles.size()).Field("events", rec.events.size());
  w.Field("duration_s", duration);
  w.Field("truncated", rec.truncated);
  if (rec.corrupt_block_at >= 0) w.Field("corrupt_block_at", rec.corrupt_block_at);
  w.Key("scenarios").BeginArray();
  for (const RecordedScenario& s : rec.scenarios) {
    w.BeginObject().Field("name", s.name).Field("robot", s.robot);
    w.Field("from_cycle", s.first_cycle).Field("at_s", s.time);
    w.EndObject();
  }
  w.EndArray();
  w.Key("event_list").BeginArray();
  for (const RecordedEvent& e : rec.events) {
    w.BeginObject().Field("at_s", e.time).Field("cycle", e.cycle_index);
    w.Field("kind", e.name).Field("detail", e.detail);
    w.EndObject();
  }
  w.EndArray();
  WriteLinkInfo(w, rec);
  w.EndObject();
}

// --verify: the planner re-run on every recorded cycle must give what it gave then.
int Verify(const std::string& file, const Recording& rec, const std::vector<Scenario>& parts) {
  const VerifyResult r = VerifyRecording(rec, parts);
  JsonWriter w(std::cout);
  w.BeginObject();
  w.Field("file", file).Field("cycles", r.cycles).Field("mismatches", r.mismatches);
  w.Field("max_qdot_error", r.max_qdot_error);
  w.Key("first_mismatch");
  if (r.first_mismatch < 0) {
    w.Null();
  } else {
    w.BeginObject().Field("cycle", r.first_mismatch).Field("detail", r.first_detail).EndObject();
  }
  // A file begun mid-run (docs/CONVENTIONS.md, Recordings: failures).
  w.Key("started_at_s");
  if (r.started_at_s < 0) {
    w.Null();
  } else {
    w.Value(r.started_at_s);
  }
  w.Field("unverified", r.unverified);
  w.Key("first_unverified");
  if (r.first_unverified < 0) {
    w.Null();
  } else {
    w.BeginObject().Field("cycle", r.first_unverified);
    w.Field("detail", r.unverified_detail).EndObject();
  }
  w.EndObject();
  std::cout << "\n";
  if (r.unverified > 0) {
    std::cerr << "tendril replay: " << file
              << ": the recording began mid-run (its first cycle at t = " << r.started_at_s
              << " s), and the planner's memory then (the local-minimum window, "
              << "an escape) is not in it: " << r.unverified
              << " of its cycles before the first reset differ from a fresh planner's (first: "
              << "cycle " << r.first_unverified << ", " << r.unverified_detail
              << ") and cannot be verified; they are not counted as mismatches\n";
  }
  if (r.mismatches == 0) return kExitOk;
  std::cerr << "tendril replay: " << file << ": " << r.mismatches << " of " << r.cycles
            << " cycles do not reproduce (first: cycle " << r.first_mismatch << ", "
            << r.first_detail << "); recorded by " << rec.header.build
            << " - another build or machine may round differently\n";
  return kExitFault;
}

int ReplayWindow(const ReplayOptions& opt, const TimedScreenshot& shot, const Recording& rec,
                 const std::vector<Scenario>& scenarios);
int ReplayFrames(const ReplayOptions& opt, const Recording& rec,
                 const std::vector<Scenario>& scenarios);

int Replay(const ReplayOptions& opt) {
  Recording rec;
  std::vector<Scenario> scenarios;
  if (!LoadRecordingForCommand("replay", opt.file, &rec, &scenarios)) return kExitUsage;
  if (opt.verify) return Verify(opt.file, rec, scenarios);
  TimedScreenshot shot;
  if (!opt.screenshot_at.empty() && !ParseScreenshotAt(opt.screenshot_at, &shot)) {
    std::cerr << "tendril replay: --screenshot-at '" << opt.screenshot_at
              << "': expected SECONDS:FILE\n";
    return kExitUsage;
  }
  if (!opt.info && opt.screenshots.empty() && !opt.headless && HaveDisplay()) {
    return ReplayWindow(opt, shot, rec, scenarios);
  }
  if (opt.info || opt.screenshots.empty()) {
    PrintInfo(rec, scenarios);
    if (opt.screenshots.empty() && !opt.info) {
      std::cerr << "tendril replay: no display (or --headless): printed the recording's info; "
                   "add --screenshots DIR to render frames, or run with a display for the "
                   "timeline window\n";
    }
    if (opt.screenshots.empty()) return kExitOk;
  }
  return ReplayFrames(opt, rec, scenarios);
}

// The timeline window (app/replay).
int ReplayWindow(const ReplayOptions& opt, const TimedScreenshot& shot, const Recording& rec,
                 const std::vector<Scenario>& scenarios) {
  ReplayGuiOptions g = opt.gui;
  g.screenshot_at = shot;
  std::string error;
  if (!ParseSize(opt.size, &g.width, &g.height, &error)) {
    std::cerr << "tendril replay: " << error << "\n";
    return kExitUsage;
  }
  g.file = opt.file;
  g.vsync = !opt.no_vsync;
  return RunReplayGui(rec, scenarios, g);
}

// --screenshots DIR: a headless frame every --every recorded seconds, each cycle drawn with its
// part's robot and meshes.
// The panel's strain and clearance of recorded cycle `c`: the strain of its q, and its body's
// clearance to the recorded spheres as `run` measures it (BodyObstacleDistance). A part with
// other kinds of obstacles shows n/a and the recorded min rho (the planner's closest PSP).
void RecordedStrainAndClearance(const RobotModel& robot, const RecordedCycle& c,
                                const Scenario& part, MetricsPanelData* panel) {
  panel->max_tendon_strain = MaxTendonStrain(robot, c.q);
  panel->has_obstacles = !c.obstacles.empty();
  if (c.obstacles.empty()) return;
  const bool spheres =
      std::all_of(part.obstacles.begin(), part.obstacles.end(),
                  [](const WorldObstacle& o) { return o.kind() == ObstacleKind::kSphere; });
  if (!spheres || part.obstacles.size() != c.obstacles.size()) {
    char note[64];
    std::snprintf(note, sizeof note, "min rho    %.2f mm", 1e3 * c.min_rho);
    panel->notes.push_back(note);
    return;
  }
  KinematicsWorkspace kin;
  UpdateKinematics(robot, c.q, &kin);
  double clearance = RunMetrics::kNotMeasured;
  for (const Obstacle& ob : c.obstacles) {
    clearance = std::min(clearance, BodyObstacleDistance(robot, kin, ob).surface);
  }
  panel->min_clearance_m = clearance;
}

int ReplayFrames(const ReplayOptions& opt, const Recording& rec,
                 const std::vector<Scenario>& scenarios) {
  ScreenshotOptions so;
  std::string error;
  if (!ParseSize(opt.size, &so.width, &so.height, &error)) {
    std::cerr << "tendril replay: " << error << "\n";
    return kExitUsage;
  }
  if (!(opt.every > 0)) {
    std::cerr << "tendril replay: --every must be > 0\n";
    return kExitUsage;
  }
  mkdir(opt.screenshots.c_str(), 0755);
  auto renderer = HeadlessRenderer::Create(so, &error);
  if (!renderer) {
    std::cerr << "tendril replay: " << error << "\n";
    return kExitFault;
  }
  SceneStyle style;
  SceneInputs in;
  in.has_target = true;
  render::Camera camera;
  bool framed = false;
  double next = 0;
  int index = 0;
  size_t part = rec.scenarios.size();  // none yet
  const Scenario* sc = nullptr;
  RecordedWorld recorded_world;  // every kind, by id, as the planner saw it
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    const RecordedCycle& c = rec.cycles[i];
    // Each cycle is drawn with its part's robot and meshes. A new part (a load) starts its own
    // target path and camera; its clock, like a reset's, restarts at 0.
    if (const size_t p = rec.ScenarioIndexOf(i); p != part) {
      part = p;
      sc = &scenarios[p];
      in.target_path.clear();
      framed = false;
      next = c.time;
    } else if (c.time < rec.cycles[i - 1].time) {
      next = c.time;
    }
    if (i % 20 == 0) in.target_path.push_back(c.target);
    if (c.time + 1e-9 < next && i + 1 != rec.cycles.size()) continue;
    in.target = c.target;
    in.params = rec.ParamsAt(i, sc->planner);
    in.obstacles = recorded_world.At(rec, i, *sc);
    AddRecordedGuide(rec, i, &in);  // the guide's path in effect, if any
    if (!framed) camera = FrameCamera(sc->robot, c.q, in), framed = true;
    const render::Scene scene = BuildScene(sc->robot, c.q, in, style);
    MetricsPanelData panel;
    panel.title = "Tendril replay";
    panel.scenario = sc->name;
    panel.planner = PlannerLabel(in.params);
    panel.time_s = c.time;
    panel.tip_error_m = (c.tip - c.target).norm();
    RecordedStrainAndClearance(sc->robot, c, *sc, &panel);
    panel.has_slice = scene.slice.visible;
    panel.slice_min = scene.slice.value_min;
    panel.slice_max = scene.slice.value_max;
    if (c.hold) panel.notes.push_back("HOLD");
    const render::Image image = renderer->Render(scene, camera, &panel);
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%04d_t%07.3f.png", index++, c.time);
    if (!WritePng(opt.screenshots + name, image, &error)) {
      std::cerr << "tendril replay: " << error << "\n";
      return kExitFault;
    }
    next += opt.every;
  }
  std::cout << "{\"frames\": " << index << ", \"dir\": \"" << JsonWriter::Escape(opt.screenshots)
            << "\"}\n";
  return kExitOk;
}

}  // namespace

void AddReplayCommand(CLI::App& app, int* exit_code) {
  auto r = std::make_shared<ReplayOptions>();
  CLI::App* replay = app.add_subcommand(
      "replay", "Replay a recording: timeline window, or headless info and frames");
  replay->add_option("file", r->file, "Recording made with --record")->required();
  replay->add_flag("--info", r->info, "Print the header and events as JSON");
  replay->add_option("--screenshots", r->screenshots, "Render frames into this folder");
  replay->add_option("--every", r->every, "Seconds between frames")->capture_default_str();
  replay->add_option("--size", r->size, "Frame or window size WxH")->capture_default_str();
  replay->add_flag("--headless", r->headless, "Do not open the window even with a display");
  replay->add_flag("--verify", r->verify,
                   "Re-run the planner on every recorded cycle and compare (exit 3 if it differs)");
  replay->add_option("--at", r->gui.at_s, "Window: start at this time on the timeline [s]")
      ->check(CLI::NonNegativeNumber);
  replay->add_flag("--paused", r->gui.paused, "Window: start paused (default: playing)");
  replay->add_option("--speed", r->gui.speed, "Window: playback speed, recorded s per wall s")
      ->check(CLI::Range(ReplayTimeline::kSpeeds[0],
                         ReplayTimeline::kSpeeds[std::size(ReplayTimeline::kSpeeds) - 1]))
      ->capture_default_str();
  replay->add_option("--slice", r->gui.slice, "Window: potential-field slice none|xy|xz|yz")
      ->check(CLI::IsMember({"none", "xy", "xz", "yz"}))
      ->capture_default_str();
  replay->add_option("--msaa", r->gui.msaa, "Window: MSAA samples (default 4; 0 on software GL)");
  replay->add_flag("--no-vsync", r->no_vsync, "Window: render as fast as possible");
  replay->add_option("--dump-state", r->gui.dump_state,
                     "Window: write the playhead and the cycle shown as JSON (every 0.2 s)");
  replay->add_option("--quit-after", r->gui.quit_after_s, "Window: close after S seconds");
  replay->add_option("--screenshot-at", r->screenshot_at,
                     "Window: S:FILE - save a screenshot S seconds after start");
  replay->callback([r, exit_code] { *exit_code = Replay(*r); });
}

}  // namespace tendril::app
