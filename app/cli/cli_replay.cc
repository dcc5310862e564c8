// `tendril replay FILE` (the timeline window with a display; headless: --info, --screenshots
// DIR --every S) and
// `tendril plot FILE --figure distances|strains|tip --out F.png [--csv F]`.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

#include "app/cli/cli_parse.h"
#include "app/cli/commands.h"
#include "app/gui/gui_context.h"
#include "app/headless/headless_renderer.h"
#include "app/headless/plot_render.h"
#include "app/replay/gui_replay.h"
#include "app/replay/replay_timeline.h"
#include "app/scene/scene_builder.h"
#include "core/base/config_error.h"
#include "core/base/json_writer.h"
#include "core/loop/simulation.h"
#include "core/record/figures.h"
#include "core/record/recording.h"
#include "core/record/replay_verify.h"
#include "core/world/scenario.h"
#include "platform/png_io.h"

namespace tendril::app {
namespace {

// Loads `file` and the scenario of each of its parts (rec->scenarios[p] -> (*scenarios)[p]),
// so that every cycle is shown with its own robot and obstacle meshes.
bool LoadFor(const std::string& cmd, const std::string& file, Recording* rec,
             std::vector<Scenario>* scenarios) {
  try {
    *rec = LoadRecording(file);
    scenarios->clear();
    for (const RecordedScenario& part : rec->scenarios) {
      try {
        scenarios->push_back(LoadRecordedScenario(part));
      } catch (const ConfigError& e) {
        throw ConfigError(file + ": the scenario from cycle " + std::to_string(part.first_cycle) +
                          " does not load: " + e.what());
      }
    }
  } catch (const ConfigError& e) {
    std::cerr << "tendril " << cmd << ": " << e.what() << "\n";
    return false;
  }
  if (rec->truncated) std::cerr << "tendril " << cmd << ": warning: " << rec->warning << "\n";
  if (rec->cycles.empty()) {
    std::cerr << "tendril " << cmd << ": " << file << ": the recording holds no cycles\n";
    return false;
  }
  return true;
}

// Cycles [begin, end) of the part that `rec`'s first cycle belongs to (parts without cycles,
// e.g. a scenario loaded and replaced while paused, are skipped).
struct Part {
  size_t index = 0, begin = 0, end = 0;
};
Part FirstPart(const Recording& rec) {
  Part p;
  p.index = rec.ScenarioIndexOf(0);
  p.end = rec.cycles.size();
  for (size_t k = p.index + 1; k < rec.scenarios.size(); ++k) {
    if (rec.scenarios[k].first_cycle > 0) {
      p.end = std::min(p.end, rec.scenarios[k].first_cycle);
      break;
    }
  }
  return p;
}

// A recording of the cycles and events of one part only, as if it had been recorded alone.
Recording Slice(const Recording& rec, const Part& part) {
  Recording out;
  out.header = rec.header;
  RecordedScenario sc = rec.scenarios[part.index];
  sc.first_cycle = 0;
  out.scenarios.push_back(sc);
  out.cycles.assign(rec.cycles.begin() + part.begin, rec.cycles.begin() + part.end);
  // An event between two parts (the "load") belongs to the later one.
  const bool last = part.end == rec.cycles.size();
  for (RecordedEvent e : rec.events) {
    if (e.cycle_index < part.begin || (e.cycle_index >= part.end && !last)) continue;
    e.cycle_index -= part.begin;
    out.events.push_back(e);
  }
  out.truncated = rec.truncated && last;
  out.warning = out.truncated ? rec.warning : "";
  return out;
}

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
    w.Field("kind", e.kind).Field("detail", e.detail);
    w.EndObject();
  }
  w.EndArray();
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
  w.EndObject();
  std::cout << "\n";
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
  if (!LoadFor("replay", opt.file, &rec, &scenarios)) return kExitUsage;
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
    in.obstacles = RecordedObstacles(c.obstacles, sc->obstacles);
    if (!framed) camera = FrameCamera(sc->robot, c.q, in), framed = true;
    const render::Scene scene = BuildScene(sc->robot, c.q, in, style);
    MetricsPanelData panel;
    panel.title = "Tendril replay";
    panel.scenario = sc->name;
    panel.planner = PlannerMethodName(in.params.method);
    panel.time_s = c.time;
    panel.tip_error_m = (c.tip - c.target).norm();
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

// A temporary file, removed when it goes out of scope.
class TempFile {
 public:
  TempFile() = default;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!path_.empty()) unlink(path_.c_str());
  }
  // `pattern` ends in XXXXXX and a suffix; empty on failure.
  std::string Create(const std::string& pattern) {
    std::vector<char> p(pattern.begin(), pattern.end());
    p.push_back(0);
    const int suffix = static_cast<int>(pattern.size() - pattern.rfind("XXXXXX") - 6);
    const int fd = mkstemps(p.data(), suffix);
    if (fd < 0) {
      std::cerr << "tendril plot: cannot create a temporary file: " << std::strerror(errno) << "\n";
      return "";
    }
    close(fd);
    path_ = p.data();
    return path_;
  }

 private:
  std::string path_;
};

// Runs `name` on the simulated plant for its duration, recording every cycle to `path`.
bool RecordScenario(const std::string& name, const std::string& planner, const std::string& path) {
  Scenario sc;
  try {
    sc = LoadScenario(name);
  } catch (const ConfigError& e) {
    std::cerr << "tendril plot: " << e.what() << "\n";
    return false;
  }
  if (!planner.empty() && !ParsePlannerMethod(planner, &sc.planner.method)) {
    std::cerr << "tendril plot: --planner: unknown method '" << planner
              << "' (pf, hardlimit, nullspace)\n";
    return false;
  }
  Simulation sim(sc);
  RecordingWriter writer;
  std::string error;
  if (!sim.Start(&error) || !writer.Open(path, sim, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return false;
  }
  const long long total = sim.TotalCycles();
  for (long long c = 0; c < total; ++c) {
    sim.Step();
    writer.WriteCycle(sim);
  }
  writer.Close();
  std::cerr << "tendril plot: ran " << sc.name << " (" << PlannerMethodName(sc.planner.method)
            << ", " << total << " cycles)\n";
  return true;
}

struct PlotOptions {
  std::string file;
  std::string scenario;  // instead of a file: run it (simulated plant) and plot that
  std::string planner;
  std::string record;  // with --scenario: keep the run's recording here
  std::string figure = "distances";
  std::string out;
  std::string csv;
  std::string size = "1200x800";
};

int Plot(const PlotOptions& opt) {
  Figure figure;
  if (!ParseFigure(opt.figure, &figure)) {
    std::cerr << "tendril plot: --figure '" << opt.figure
              << "': expected distances, strains or tip\n";
    return kExitUsage;
  }
  int w = 0, h = 0;
  std::string error;
  if (!ParseSize(opt.size, &w, &h, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitUsage;
  }
  if (opt.out.empty() && opt.csv.empty()) {
    std::cerr << "tendril plot: give --out F.png and/or --csv F.csv\n";
    return kExitUsage;
  }
  if (opt.file.empty() == opt.scenario.empty()) {
    std::cerr << "tendril plot: give a recording FILE or --scenario NAME (one of them)\n";
    return kExitUsage;
  }
  std::string file = opt.file;
  TempFile temp;
  if (!opt.scenario.empty()) {
    file = opt.record.empty() ? temp.Create("/tmp/tendril-plot-XXXXXX.trec") : opt.record;
    if (file.empty() || !RecordScenario(opt.scenario, opt.planner, file)) return kExitUsage;
  }
  Recording all;
  std::vector<Scenario> scenarios;
  if (!LoadFor("plot", file, &all, &scenarios)) return kExitUsage;
  // A figure is of one robot and world: the first part, when the operator loaded others.
  const Part first = FirstPart(all);
  if (first.end < all.cycles.size()) {
    const RecordedScenario& to = all.scenarios[all.ScenarioIndexOf(first.end)];
    std::cerr << "tendril plot: warning: " << file << ": the recording switches to scenario '"
              << to.name << "' at cycle " << first.end << "; plotting cycles 0.." << first.end - 1
              << " of scenario '" << all.scenarios[first.index].name << "'\n";
  }
  const Recording rec = Slice(all, first);
  const Scenario& sc = scenarios[first.index];
  const PlotSpec plot = MakeFigure(rec, sc.robot, figure);
  if (figure == Figure::kDistances && plot.series.empty()) {
    std::cerr << "tendril plot: " << file << ": the recording has no obstacles\n";
    return kExitUsage;
  }
  PlotSpec shown = plot;
  if (figure == Figure::kDistances) {
    // Distances are to the obstacle's centre; its influence begins at rho0 from its surface.
    const double r = rec.cycles[0].obstacles[0].radius;
    shown.references.push_back({sc.planner.rho0 + r, "influence (rho0 + r)"});
  }
  if (!opt.csv.empty() && !WritePlotCsv(plot, opt.csv, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitFault;
  }
  if (!opt.out.empty() && !RenderPlotPng(shown, w, h, opt.out, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitFault;
  }
  std::cout << "{\"figure\": \"" << opt.figure << "\", \"out\": \"" << JsonWriter::Escape(opt.out)
            << "\", \"series\": " << plot.series.size() << "}\n";
  return kExitOk;
}

}  // namespace

void AddReplayCommands(CLI::App& app, int* exit_code) {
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

  auto p = std::make_shared<PlotOptions>();
  CLI::App* plot =
      app.add_subcommand("plot", "Plot a paper figure from a recording (or a fresh run)");
  plot->add_option("file", p->file, "Recording made with --record");
  plot->add_option("--scenario", p->scenario,
                   "Instead of FILE: run this scenario (simulated) and plot the run");
  plot->add_option("--planner", p->planner, "With --scenario: pf | hardlimit | nullspace");
  plot->add_option("--record", p->record, "With --scenario: keep the run's recording as FILE");
  plot->add_option("--figure", p->figure, "distances | strains | tip")->capture_default_str();
  plot->add_option("--out", p->out, "PNG to write");
  plot->add_option("--csv", p->csv, "Also export the plotted series as CSV");
  plot->add_option("--size", p->size, "Image size WxH")->capture_default_str();
  plot->callback([p, exit_code] { *exit_code = Plot(*p); });
}

}  // namespace tendril::app
