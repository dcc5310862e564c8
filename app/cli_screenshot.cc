// `tendril screenshot --out F.png [--size WxH] [--time S] --scenario NAME`: one headless frame
// through OSMesa (DESIGN.md 5). Until scenarios land, the arm comes from --robot/--q and the
// world from --obstacle/--target.
#include <iostream>
#include <memory>

#include "app/cli_parse.h"
#include "app/commands.h"
#include "app/headless_renderer.h"
#include "app/png_io.h"
#include "app/scene_builder.h"
#include "core/config_error.h"
#include "core/json_writer.h"

namespace tendril::app {
namespace {

struct ScreenshotCli {
  std::string out;
  std::string size = "1280x720";
  double time = 0;
  std::string scenario;
  std::string robot = "paper-sim";
  std::string q;
  std::vector<std::string> obstacles;  // "x,y,z,r" each
  std::string obstacle_mesh;
  std::string target;  // "x,y,z"
  std::string slice = "xz";
  std::string view;  // "azimuth_deg,elevation_deg[,distance_m]"
  bool no_panels = false;
  bool environment = false;
};

int Fail(const std::string& message, int code) {
  std::cerr << "tendril screenshot: " << message << "\n";
  return code;
}

int RunScreenshot(const ScreenshotCli& cli) {
  ScreenshotOptions options;
  std::string error;
  if (!ParseSize(cli.size, &options.width, &options.height, &error)) return Fail(error, kExitUsage);
  if (!cli.scenario.empty()) {
    return Fail("--scenario '" + cli.scenario +
                    "': scenarios are not available in this build yet; use --robot/--q with "
                    "--obstacle and --target",
                kExitUsage);
  }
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
    in.obstacles.push_back({Vec3(v[0], v[1], v[2]), v[3], cli.obstacle_mesh});
  }
  if (!cli.target.empty()) {
    std::vector<double> v;
    if (!ParseDoubles("--target", cli.target, &v, &error)) return Fail(error, kExitUsage);
    if (v.size() != 3) return Fail("--target '" + cli.target + "': expected x,y,z [m]", kExitUsage);
    in.has_target = true;
    in.target = Vec3(v[0], v[1], v[2]);
  }
  SceneStyle style;
  style.environment = cli.environment;
  if (cli.slice == "none")
    style.slice = SlicePlane::kNone;
  else if (cli.slice == "xy")
    style.slice = SlicePlane::kXY;
  else if (cli.slice == "xz")
    style.slice = SlicePlane::kXZ;
  else if (cli.slice == "yz")
    style.slice = SlicePlane::kYZ;
  else
    return Fail("--slice '" + cli.slice + "': expected none, xy, xz or yz", kExitUsage);

  const render::Scene scene = BuildScene(model, q, in, style);
  render::Camera camera = FrameCamera(model, q, in);
  if (!cli.view.empty()) {
    std::vector<double> v;
    if (!ParseDoubles("--view", cli.view, &v, &error)) return Fail(error, kExitUsage);
    if (v.size() < 2 || v.size() > 3 || std::abs(v[1]) >= 89.5 || (v.size() == 3 && v[2] <= 0)) {
      return Fail("--view '" + cli.view +
                      "': expected azimuth_deg,elevation_deg[,distance_m] "
                      "with |elevation| < 89.5",
                  kExitUsage);
    }
    camera.azimuth = v[0] * M_PI / 180;
    camera.elevation = v[1] * M_PI / 180;
    if (v.size() == 3) camera.distance = v[2];
  }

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

  JsonWriter w(std::cout, false);
  w.BeginObject();
  w.Field("out", cli.out).Field("width", image.width).Field("height", image.height);
  w.Field("frame_ms", renderer->last_frame_ms()).Field("msaa_samples", renderer->samples());
  w.Field("renderer", renderer->Description());
  w.EndObject();
  std::cout << "\n";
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
  cmd->add_option("--scenario", cli->scenario, "Scenario name in config/scenarios, or a file");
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
