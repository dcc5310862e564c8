// `tendril screenshot --out F.png [--size WxH] [--time S] --scenario NAME`: one headless frame
// through OSMesa (docs/CONVENTIONS.md, Command line). With --scenario the simulation runs to --time
// first; without it the arm comes from --robot/--q and the world from --obstacle/--target.
#include <algorithm>
#include <iostream>
#include <memory>

#include "app/cli/cli_parse.h"
#include "app/cli/commands.h"
#include "app/headless/headless_renderer.h"
#include "app/headless/sim_frames.h"
#include "app/scene/scene_builder.h"
#include "core/base/config_error.h"
#include "core/base/json_writer.h"
#include "core/loop/simulation.h"
#include "core/world/scenario.h"
#include "core/world/scenario_overrides.h"
#include "platform/png_io.h"

namespace tendril::app {
namespace {

struct ScreenshotCli {
  std::string out;
  std::string size = "1280x720";
  double time = 0;
  std::string times;  // "t1,t2,...": a montage of frames, two per row (the paper's Figs. 3-5)
  std::string scenario;
  std::vector<std::string> sets;  // --set KEY=VALUE, with --scenario
  std::string robot = "paper-sim";
  std::string q;
  std::vector<std::string> obstacles;  // "x,y,z,r" each
  std::string obstacle_mesh;
  std::string target;  // "x,y,z"
  std::string slice = "xy";
  std::string view;  // "azimuth_deg,elevation_deg[,distance_m]"
  bool no_panels = false;
  bool environment = false;
};

int Fail(const std::string& message, int code) {
  std::cerr << "tendril screenshot: " << message << "\n";
  return code;
}

bool ParseSlice(const std::string& text, SlicePlane* plane) {
  if (text == "none")
    *plane = SlicePlane::kNone;
  else if (text == "xy")
    *plane = SlicePlane::kXY;
  else if (text == "xz")
    *plane = SlicePlane::kXZ;
  else if (text == "yz")
    *plane = SlicePlane::kYZ;
  else
    return false;
  return true;
}

// --view azimuth_deg,elevation_deg[,distance_m] on top of the automatic framing.
struct ViewOverride {
  bool set = false;
  double azimuth = 0, elevation = 0, distance = 0;  // [rad], [m]; distance 0 keeps the framing
};

bool ParseView(const std::string& text, ViewOverride* view, std::string* error) {
  if (text.empty()) return true;
  std::vector<double> v;
  if (!ParseDoubles("--view", text, &v, error)) return false;
  if (v.size() < 2 || v.size() > 3 || std::abs(v[1]) >= 89.5 || (v.size() == 3 && v[2] <= 0)) {
    *error = "--view '" + text +
             "': expected azimuth_deg,elevation_deg[,distance_m] with |elevation| < 89.5";
    return false;
  }
  view->set = true;
  view->azimuth = v[0] * M_PI / 180;
  view->elevation = v[1] * M_PI / 180;
  view->distance = v.size() == 3 ? v[2] : 0;
  return true;
}

void ApplyView(const ViewOverride& view, render::Camera* camera) {
  if (!view.set) return;
  camera->azimuth = view.azimuth;
  camera->elevation = view.elevation;
  if (view.distance > 0) camera->distance = view.distance;
}

void PrintResult(const std::string& out, const render::Image& image, const HeadlessRenderer& r,
                 double sim_time) {
  JsonWriter w(std::cout, false);
  w.BeginObject();
  w.Field("out", out).Field("width", image.width).Field("height", image.height);
  if (sim_time >= 0) w.Field("time_s", sim_time);
  w.Field("frame_ms", r.last_frame_ms()).Field("msaa_samples", r.samples());
  w.Field("renderer", r.Description());
  w.EndObject();
  std::cout << "\n";
}

// Frames side by side, `columns` per row, in reading order; the rest of a last row is white.
render::Image Montage(const std::vector<render::Image>& frames, int columns) {
  const int w = frames[0].width, h = frames[0].height;
  const int rows = static_cast<int>((frames.size() + columns - 1) / columns);
  render::Image out;
  out.width = w * columns;
  out.height = h * rows;
  out.rgba.assign(static_cast<size_t>(out.width) * out.height * 4, 255);
  for (size_t k = 0; k < frames.size(); ++k) {
    const int x0 = static_cast<int>(k % columns) * w, y0 = static_cast<int>(k / columns) * h;
    for (int y = 0; y < h; ++y) {
      const uint8_t* src = &frames[k].rgba[static_cast<size_t>(y) * w * 4];
      std::copy(src, src + w * 4, &out.rgba[(static_cast<size_t>(y0 + y) * out.width + x0) * 4]);
    }
  }
  return out;
}

// --scenario: runs the simulation to --time (or each of --times), then renders its state.
int RunScenarioScreenshot(const ScreenshotCli& cli, ScreenshotOptions options,
                          const SceneStyle& style, const ViewOverride& view) {
  Scenario sc;
  try {
    sc = LoadScenario(cli.scenario, cli.sets);
  } catch (const ConfigError& e) {
    return Fail(e.what(), kExitUsage);
  }
  std::vector<double> times = {cli.time};
  std::string error;
  if (!cli.times.empty() && !ParseDoubles("--times", cli.times, &times, &error)) {
    return Fail(error, kExitUsage);
  }
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    if (!(t >= 0) || t > sc.sim.duration + 1e-9) {
      return Fail("time " + std::to_string(t) + ": must be within the scenario's duration [0, " +
                      std::to_string(sc.sim.duration) + "] s",
                  kExitUsage);
    }
    if (i > 0 && t < times[i - 1]) return Fail("--times must be in increasing order", kExitUsage);
  }
  Simulation sim(sc);
  if (!sim.Start(&error)) return Fail("plant failed to start: " + error, kExitFault);
  options.panels = !cli.no_panels;
  auto recorder = SimFrameRecorder::Create(options, style, &error);
  if (!recorder) return Fail(error, kExitFault);
  recorder->set_show_frame_time(times.size() == 1);  // a montage is a figure: same every time
  sim.Step();  // the planner's view of the initial state (PSPs, field)
  recorder->Observe(sim);
  render::Camera camera = recorder->camera();
  ApplyView(view, &camera);
  recorder->set_camera(camera);
  long long done = 1;
  std::vector<render::Image> frames;
  for (double t : times) {
    const long long cycles = std::min(sim.TotalCycles(), std::llround(t / sc.sim.dt));
    for (; done < cycles; ++done) {
      sim.Step();
      recorder->Observe(sim);
    }
    frames.push_back(recorder->Render(sim));
  }
  const render::Image image = frames.size() == 1 ? frames[0] : Montage(frames, 2);
  if (!WritePng(cli.out, image, &error)) return Fail(error, kExitFault);
  PrintResult(cli.out, image, recorder->renderer(), sim.time());
  return kExitOk;
}

int RunScreenshot(const ScreenshotCli& cli) {
  ScreenshotOptions options;
  std::string error;
  if (!ParseSize(cli.size, &options.width, &options.height, &error)) return Fail(error, kExitUsage);
  SceneStyle style;
  style.environment = cli.environment;
  if (!ParseSlice(cli.slice, &style.slice)) {
    return Fail("--slice '" + cli.slice + "': expected none, xy, xz or yz", kExitUsage);
  }
  ViewOverride view;
  if (!ParseView(cli.view, &view, &error)) return Fail(error, kExitUsage);
  if (cli.scenario.empty() && !cli.sets.empty()) {
    return Fail("--set sets scenario keys: it needs --scenario", kExitUsage);
  }
  if (!cli.scenario.empty()) return RunScenarioScreenshot(cli, options, style, view);
  RobotModel model;
  try {
    model = LoadRobotModel(cli.robot);
  } catch (const ConfigError& e) {
    return Fail(e.what(), kExitUsage);
  }
  VecQ q;
  if (!ParseActuators(model, cli.q, &q, &error)) return Fail(error, kExitUsage);

  // World: obstacles and target from the command line.
  SceneInputs in;
  for (const std::string& text : cli.obstacles) {
    std::vector<double> v;
    if (!ParseDoubles("--obstacle", text, &v, &error)) return Fail(error, kExitUsage);
    if (v.size() != 4 || !(v[3] > 0)) {
      return Fail("--obstacle '" + text + "': expected x,y,z,radius with radius > 0 [m]",
                  kExitUsage);
    }
    in.obstacles.push_back(WorldObstacle::Sphere(Vec3(v[0], v[1], v[2]), v[3], cli.obstacle_mesh));
  }
  if (!cli.target.empty()) {
    std::vector<double> v;
    if (!ParseDoubles("--target", cli.target, &v, &error)) return Fail(error, kExitUsage);
    if (v.size() != 3) return Fail("--target '" + cli.target + "': expected x,y,z [m]", kExitUsage);
    in.has_target = true;
    in.target = Vec3(v[0], v[1], v[2]);
  }
  const render::Scene scene = BuildScene(model, q, in, style);
  render::Camera camera = FrameCamera(model, q, in);
  ApplyView(view, &camera);

  // Render headless and write the PNG.
  options.panels = !cli.no_panels;
  auto renderer = HeadlessRenderer::Create(options, &error);
  if (!renderer) return Fail(error, kExitFault);
  MetricsPanelData panel;
  panel.scenario = "robot " + model.name;
  panel.time_s = cli.time;
  panel.has_slice = scene.slice.visible;
  panel.slice_min = scene.slice.value_min;
  panel.slice_max = scene.slice.value_max;
  const render::Image image = renderer->Render(scene, camera, &panel);
  if (!WritePng(cli.out, image, &error)) return Fail(error, kExitFault);

  PrintResult(cli.out, image, *renderer, -1);
  return kExitOk;
}

}  // namespace

void AddScreenshotCommand(CLI::App& app, int* exit_code) {
  auto cli = std::make_shared<ScreenshotCli>();
  CLI::App* cmd = app.add_subcommand(
      "screenshot", "Render one frame headless (OSMesa, no display) into a PNG file");
  cmd->add_option("--out", cli->out, "PNG file to write")->required();
  cmd->add_option("--size", cli->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--time", cli->time, "Scenario time of the frame [s]");
  cmd->add_option("--times", cli->times,
                  "t1,t2,...: a montage of frames at these times, two per row [s]");
  cmd->add_option("--scenario", cli->scenario, "Scenario name in config/scenarios, or a file");
  AddSetOption(cmd, &cli->sets);
  cmd->add_option("--robot", cli->robot, "Robot name in config/robots, or a YAML file")
      ->capture_default_str();
  cmd->add_option("--q", cli->q, "Actuator vector x,y,z,roll,pitch,yaw,l11,... [m, rad]");
  cmd->add_option("--obstacle", cli->obstacles, "Spherical obstacle x,y,z,radius [m]; repeatable");
  cmd->add_option("--obstacle-mesh", cli->obstacle_mesh,
                  "Mesh drawn for every obstacle, scaled onto its sphere (assets/ relative)");
  cmd->add_option("--target", cli->target, "Target position x,y,z [m]");
  cmd->add_option("--slice", cli->slice, "Potential-field slice through the target: none|xy|xz|yz")
      ->capture_default_str();
  cmd->add_option("--view", cli->view, "Camera azimuth_deg,elevation_deg[,distance_m]");
  cmd->add_flag("--no-panels", cli->no_panels, "Leave out the ImGui panels");
  cmd->add_flag("--environment", cli->environment, "Draw the example environment mesh");
  cmd->callback([cli, exit_code] { *exit_code = RunScreenshot(*cli); });
}

}  // namespace tendril::app
