#include "python/py_scenario.h"

#include <pybind11/stl.h>

#include <cmath>

#include "core/base/config_error.h"
#include "core/base/overloaded.h"
#include "core/world/scenario_overrides.h"
#include "python/bindings.h"
#include "python/convert.h"

namespace tendril::py {
namespace {

void CheckIndex(const Scenario& sc, int i) {
  if (i < 0 || i >= static_cast<int>(sc.obstacles.size()))
    throw pyb::index_error("obstacle " + std::to_string(i) + ": the scenario has " +
                           std::to_string(sc.obstacles.size()) + " obstacles");
}

}  // namespace

pyb::dict ObstacleDict(const WorldObstacle& o) {
  pyb::dict d;
  d["id"] = o.id;
  if (!o.name.empty()) d["name"] = o.name;  // a scenario's name: (docs/KEYS.md)
  d["kind"] = ObstacleKindName(o.kind());
  d["center"] = FromVec3(o.center);
  d["velocity"] = FromVec3(o.velocity);
  d["time"] = o.time;
  d["dragged"] = o.dragged;
  if (o.kind() != ObstacleKind::kSphere) d["rpy"] = FromVec3(o.rpy);
  // The shape by the scenario file's keys (docs/KEYS.md, Obstacles).
  std::visit(Overloaded{[&d](const SphereShape& sphere) {
                          d["radius"] = sphere.radius;
                          if (!sphere.draw_mesh.empty()) d["mesh"] = sphere.draw_mesh;
                        },
                        [&d](const CapsuleShape& capsule) {
                          d["radius"] = capsule.radius;
                          d["a"] = FromVec3(capsule.a);
                          d["b"] = FromVec3(capsule.b);
                        },
                        [&d](const BoxShape& box) { d["size"] = FromVec3(box.size); },
                        [&d](const MeshShape& mesh) {
                          d["mesh"] = mesh.file;
                          d["scale"] = mesh.scale;
                        },
                        [&d](const PointSetShape& set) {
                          d["radius"] = set.radius;
                          if (!set.file.empty()) d["points"] = set.file;
                        }},
             o.shape);
  return d;
}

WorldObstacle SphereFrom(pyb::handle center, double radius, pyb::handle velocity) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw pyb::value_error("radius: must be a finite number > 0 [m]");
  WorldObstacle o = WorldObstacle::Sphere(ToVec3(center, "center"), radius);
  if (!velocity.is_none()) o.velocity = ToVec3(velocity, "velocity");
  return o;
}

void BindScenarioClass(pyb::module_& m) {
  pyb::class_<PyScenario>(m, "Scenario",
                          "A scenario file (robot, planner parameters, start, target, obstacles); "
                          "a Simulation copies it.")
      .def_static(
          "load",
          [](const std::string& name, const std::vector<std::string>& sets) {
            return PyScenario{sets.empty() ? LoadScenario(name) : LoadScenario(name, sets)};
          },
          pyb::arg("name_or_path"), pyb::arg("set") = std::vector<std::string>(),
          "A scenario of config/scenarios by name, or a file; set: 'KEY=VALUE' settings as "
          "`tendril run --set` takes them. Raises tendril.ConfigError 'file:line: what is wrong' "
          "(or '--set TEXT: ...').")
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& origin, bool recorded) {
            return PyScenario{LoadScenarioFromYaml(
                text, origin, recorded ? ScenarioText::kRecorded : ScenarioText::kFile)};
          },
          pyb::arg("text"), pyb::arg("origin") = "<string>", pyb::arg("recorded") = false,
          "A scenario from a file's text; recorded=True for the text a recording carries "
          "(read_recording's header['scenario_yaml'], a part's 'yaml').")
      .def(
          "to_yaml", [](const PyScenario& s) { return ScenarioToYaml(s.sc); },
          "The scenario as a file that Scenario.load reads back to the same scenario.")
      .def("copy", [](const PyScenario& s) { return PyScenario{s.sc}; })
      .def_property(
          "name", [](const PyScenario& s) { return s.sc.name; },
          [](PyScenario& s, const std::string& n) { s.sc.name = n; })
      .def_property_readonly("file", [](const PyScenario& s) { return s.sc.file; })
      .def_property_readonly(
          "robot",
          [](const PyScenario& s) { return PyRobot{std::make_shared<RobotModel>(s.sc.robot)}; })
      .def_property_readonly("dt", [](const PyScenario& s) { return s.sc.sim.dt; })
      .def_property(
          "duration", [](const PyScenario& s) { return s.sc.sim.duration; },
          [](PyScenario& s, pyb::handle v) {
            const double d = ToFinite(v, "duration");
            if (!(d > 0) || d / s.sc.sim.dt > 1e9)
              throw pyb::value_error("duration: must be > 0 s and at most 1e9 cycles");
            s.sc.sim.duration = d;
          })
      .def_property(
          "initial_q", [](const PyScenario& s) { return FromQ(s.sc.initial_q); },
          [](PyScenario& s, pyb::handle q) { s.sc.initial_q = ToQ(s.sc.robot, q, "initial_q"); })
      .def_property(
          "params", [](const PyScenario& s) { return s.sc.planner; },
          [](PyScenario& s, const PlannerParams& p) { s.sc.planner = p; },
          "A copy of the planner parameters; assign one back to change them.")
      .def("param",
           [](const PyScenario& s, const std::string& k) { return GetParam(s.sc.planner, k); })
      .def("set_param", [](PyScenario& s, const std::string& k,
                           pyb::handle v) { SetParam(&s.sc.planner, k, v); })
      .def_property_readonly(
          "target", [](const PyScenario& s) { return FromVec3(s.sc.target.At(0)); },
          "The target at t = 0 [m].")
      .def(
          "set_target",
          [](PyScenario& s, pyb::handle position, pyb::handle velocity) {
            TargetSpec t;
            t.position = ToVec3(position, "position");
            if (!velocity.is_none()) t.velocity = ToVec3(velocity, "velocity");
            s.sc.target = t;
          },
          pyb::arg("position"), pyb::arg("velocity") = pyb::none(),
          "A target at `position` [m], static or moving at `velocity` [m/s].")
      .def_property_readonly("obstacles",
                             [](const PyScenario& s) {
                               pyb::list out;
                               for (const WorldObstacle& o : s.sc.obstacles)
                                 out.append(ObstacleDict(o));
                               return out;
                             })
      .def(
          "add_sphere",
          [](PyScenario& s, pyb::handle center, double radius, pyb::handle velocity) {
            s.sc.obstacles.push_back(SphereFrom(center, radius, velocity));
            return static_cast<int>(s.sc.obstacles.size()) - 1;
          },
          pyb::arg("center"), pyb::arg("radius"), pyb::arg("velocity") = pyb::none(),
          "Adds a sphere obstacle; returns its index.")
      .def("remove_obstacle",
           [](PyScenario& s, int i) {
             CheckIndex(s.sc, i);
             s.sc.obstacles.erase(s.sc.obstacles.begin() + i);
           })
      .def("__repr__", [](const PyScenario& s) {
        return "<tendril.Scenario '" + s.sc.name + "': robot '" + s.sc.robot.name + "', " +
               std::to_string(s.sc.obstacles.size()) + " obstacles, " +
               std::to_string(s.sc.sim.duration) + " s>";
      });

  m.def("list_scenarios", &ListScenarios, "Names of the scenarios shipped in config/scenarios.");
}

}  // namespace tendril::py
