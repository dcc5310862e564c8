// `tendril fk --robot NAME|FILE --q v,v,...`: forward kinematics and tip Jacobian as JSON.
#include <iostream>

#include "app/cli/cli_parse.h"
#include "app/cli/commands.h"
#include "core/base/config_error.h"
#include "core/base/json_writer.h"
#include "core/model/kinematics.h"

namespace tendril::app {
namespace {

struct FkOptions {
  std::string robot = "paper-sim";
  std::string q;
};

int RunFk(const FkOptions& opt) {
  RobotModel model;
  try {
    model = LoadRobotModel(opt.robot);
  } catch (const ConfigError& e) {
    std::cerr << "tendril fk: " << e.what() << "\n";
    return kExitUsage;
  }
  VecQ q;
  std::string error;
  if (!ParseActuators(model, opt.q, &q, &error)) {
    std::cerr << "tendril fk: " << error << "\n";
    return kExitUsage;
  }
  KinematicsWorkspace ws;
  UpdateKinematics(model, q, &ws);
  const int n = model.num_segments();
  Vec3 tip;
  Jac3 J;
  PointJacobian(model, ws, n - 1, 1.0, &tip, &J);

  JsonWriter w(std::cout);
  w.BeginObject();
  w.Key("robot").BeginObject();
  w.Field("name", model.name).Field("segments", n);
  w.Field("tendon_radius_m", model.segments[0].tendon_radius);
  w.EndObject();
  w.Key("q").Vector(q, model.dof());
  w.Key("segments").BeginArray();
  for (int i = 0; i < n; ++i) {
    w.BeginObject();
    w.Field("kappa", ws.shape[i].kappa()).Field("phi", ws.shape[i].phi());
    w.Field("s", ws.shape[i].s);
    w.EndObject();
  }
  w.EndArray();
  w.Key("tip").Vector(tip, 3);
  w.Key("segment_ends").BeginArray();
  for (int i = 1; i <= n; ++i) w.Vector(ws.frame_o[i], 3);
  w.EndArray();
  w.Key("jacobian_tip").BeginArray();
  for (int r = 0; r < 3; ++r) w.Vector(J.row(r), model.dof());
  w.EndArray();
  w.EndObject();
  return kExitOk;
}

}  // namespace

void AddFkCommand(CLI::App& app, int* exit_code) {
  auto opt = std::make_shared<FkOptions>();
  CLI::App* cmd =
      app.add_subcommand("fk", "Forward kinematics and tip Jacobian of a robot as JSON");
  cmd->add_option("--robot", opt->robot, "Robot name in config/robots, or a YAML file")
      ->capture_default_str();
  cmd->add_option("--q", opt->q,
                  "Actuator vector x,y,z,roll,pitch,yaw,l11,l12,l13,... [m, rad]; "
                  "default: the straight arm");
  cmd->callback([opt, exit_code] { *exit_code = RunFk(*opt); });
}

}  // namespace tendril::app
