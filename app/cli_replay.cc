// `tendril replay FILE` (headless: --info, --screenshots DIR --every S) and
// `tendril plot FILE --figure distances|strains|tip --out F.png [--csv F]`.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include "app/cli_parse.h"
#include "app/commands.h"
#include "app/headless_renderer.h"
#include "app/plot_render.h"
#include "app/png_io.h"
#include "app/scene_builder.h"
#include "core/config_error.h"
#include "core/figures.h"
#include "core/json_writer.h"
#include "core/recording.h"
#include "core/scenario.h"

namespace tendril::app {
namespace {

// The scenario a recording was made from (its header carries the whole file).
Scenario ScenarioOf(const Recording& rec) {
  char path[] = "/tmp/tendril-replay-XXXXXX.yaml";
  const int fd = mkstemps(path, 5);
  if (fd < 0) throw ConfigError("cannot create a temporary file for the recorded scenario");
  { std::ofstream(path) << rec.header.scenario_yaml; }
  close(fd);
  try {
    Scenario sc = LoadScenario(path);
    unlink(path);
    return sc;
  } catch (...) {
    unlink(path);
    throw;
  }
}

bool LoadFor(const std::string& cmd, const std::string& file, Recording* rec, Scenario* sc) {
  try {
    *rec = LoadRecording(file);
    *sc = ScenarioOf(*rec);
  } catch (const ConfigError& e) {
    std::cerr << "tendril " << cmd << ": " << e.what() << "\n";
    return false;
  }
  if (rec->truncated) std::cerr << "tendril " << cmd << ": warning: " << rec->warning << "\n";
  if (rec->cycles.empty()) {
    std::cerr << "tendril " << cmd << ": " << file << ": the recording holds no cycles\n";
    return false;
  }
  if (sc->robot.dof() != rec->header.dof) {
    std::cerr << "tendril " << cmd << ": " << file << ": robot '" << sc->robot.name << "' has "
              << sc->robot.dof() << " actuators, the recording " << rec->header.dof << "\n";
    return false;
  }
  return true;
}

struct ReplayOptions {
  std::string file;
  bool info = false;
  std::string screenshots;
  double every = 1.0;
  std::string size = "1280x720";
};

void PrintInfo(const Recording& rec) {
  JsonWriter w(std::cout);
  w.BeginObject();
  w.Field("version", static_cast<int>(rec.header.version));
  w.Field("robot", rec.header.robot).Field("scenario", rec.header.scenario);
  w.Field("planner", rec.header.planner).Field("build", rec.header.build);
  w.Field("cycles", rec.cycles.size()).Field("events", rec.events.size());
  w.Field("duration_s", rec.cycles.back().time - rec.cycles.front().time + rec.header.dt);
  w.Field("truncated", rec.truncated);
  w.Key("event_list").BeginArray();
  for (const RecordedEvent& e : rec.events) {
    w.BeginObject().Field("at_s", e.time).Field("kind", e.kind).Field("detail", e.detail);
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

int Replay(const ReplayOptions& opt) {
  Recording rec;
  Scenario sc;
  if (!LoadFor("replay", opt.file, &rec, &sc)) return kExitUsage;
  if (opt.info || opt.screenshots.empty()) {
    PrintInfo(rec);
    if (opt.screenshots.empty() && !opt.info) {
      std::cerr << "tendril replay: headless; add --screenshots DIR to render frames, or open "
                   "the GUI replay with a display\n";
    }
    if (opt.screenshots.empty()) return kExitOk;
  }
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
  in.params = sc.planner;
  in.has_target = true;
  render::Camera camera;
  bool framed = false;
  double next = rec.cycles.front().time;
  int index = 0;
  for (size_t i = 0; i < rec.cycles.size(); ++i) {
    const RecordedCycle& c = rec.cycles[i];
    if (i % 20 == 0) in.target_path.push_back(c.target);
    if (c.time + 1e-9 < next && i + 1 != rec.cycles.size()) continue;
    in.target = c.target;
    in.obstacles.clear();
    for (size_t b = 0; b < c.obstacles.size(); ++b) {
      const std::string mesh = b < sc.obstacles.size() ? sc.obstacles[b].mesh : "";
      in.obstacles.push_back({c.obstacles[b].center, c.obstacles[b].radius, mesh});
    }
    if (!framed) camera = FrameCamera(sc.robot, c.q, in), framed = true;
    const render::Scene scene = BuildScene(sc.robot, c.q, in, style);
    MetricsPanelData panel;
    panel.title = "Tendril replay";
    panel.scenario = rec.header.scenario;
    panel.planner = rec.header.planner;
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

struct PlotOptions {
  std::string file;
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
  Recording rec;
  Scenario sc;
  if (!LoadFor("plot", opt.file, &rec, &sc)) return kExitUsage;
  const PlotSpec plot = MakeFigure(rec, sc.robot, figure);
  if (figure == Figure::kDistances && plot.series.empty()) {
    std::cerr << "tendril plot: " << opt.file << ": the recording has no obstacles\n";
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
  CLI::App* replay = app.add_subcommand("replay", "Replay a recording (headless: info, frames)");
  replay->add_option("file", r->file, "Recording made with --record")->required();
  replay->add_flag("--info", r->info, "Print the header and events as JSON");
  replay->add_option("--screenshots", r->screenshots, "Render frames into this folder");
  replay->add_option("--every", r->every, "Seconds between frames")->capture_default_str();
  replay->add_option("--size", r->size, "Frame size WxH")->capture_default_str();
  replay->callback([r, exit_code] { *exit_code = Replay(*r); });

  auto p = std::make_shared<PlotOptions>();
  CLI::App* plot = app.add_subcommand("plot", "Plot a paper figure from a recording");
  plot->add_option("file", p->file, "Recording made with --record")->required();
  plot->add_option("--figure", p->figure, "distances | strains | tip")->capture_default_str();
  plot->add_option("--out", p->out, "PNG to write");
  plot->add_option("--csv", p->csv, "Also export the plotted series as CSV");
  plot->add_option("--size", p->size, "Image size WxH")->capture_default_str();
  plot->callback([p, exit_code] { *exit_code = Plot(*p); });
}

}  // namespace tendril::app
