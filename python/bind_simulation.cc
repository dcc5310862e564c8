// A Simulation driven from Python (docs/ARCHITECTURE.md, Data flow of a cycle): steps with the GIL
// released, the state as arrays, HOLD and re-arm, and the world and parameters edited between
// steps. run() gives the summary `tendril run` prints (core/loop/run_summary.h).
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "core/estimate/observer_estimator.h"
#include "core/loop/run_summary.h"
#include "core/loop/simulation.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "python/py_scenario.h"

namespace tendril::py {
namespace {

class PySimulation {
 public:
  PySimulation(const PyScenario& scenario, const std::string& plant) {
    if (plant != "sim")
      throw pyb::value_error("plant: '" + plant +
                             "' is not available from Python; only 'sim' (the robot file's "
                             "simulated arm; emulator and prototype run through `tendril run "
                             "--plant`)");
    sim_ = std::make_unique<Simulation>(scenario.sc);
    sim_->SetEstimator(MakeStateEstimator(scenario.sc.sim.estimate, sim_->robot()));
    std::string error;
    if (!sim_->Start(&error)) throw std::runtime_error("plant failed to start: " + error);
  }

  void Step(long long n) {
    if (n < 0) throw pyb::value_error("n: must be >= 0");
    CheckRunning();
    pyb::gil_scoped_release release;
    for (long long i = 0; i < n; ++i) sim_->Step();
  }

  pyb::object Run() {
    CheckRunning();
    {
      pyb::gil_scoped_release release;
      for (long long c = sim_->cycle(); c < sim_->TotalCycles(); ++c) sim_->Step();
      sim_->Stop();
    }
    stopped_ = true;
    return Summary();
  }

  // The run's summary so far, as `tendril run` writes it (its JSON through json.loads).
  pyb::object Summary() const {
    std::ostringstream os;
    RunSummaryExtras extras;
    extras.fields = [&](JsonWriter& w) { w.Field("ended_in_hold", sim_->holding()); };
    WriteRunSummary(os, *sim_, &extras);
    return pyb::module_::import("json").attr("loads")(os.str());
  }

  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }

  // The world's index of the obstacle `obstacle` names: its stable id (an int, what add_sphere
  // returns and obstacle_ids lists) or its name (a str). Ids, unlike list positions, stay with
  // their obstacle when an earlier one is removed (docs/ARCHITECTURE.md, The obstacle table).
  int Index(pyb::handle obstacle) const {
    const World& w = sim_->world();
    if (pyb::isinstance<pyb::str>(obstacle)) {
      const std::string name = obstacle.cast<std::string>();
      const int i = w.FindByName(name);
      if (i < 0) throw pyb::key_error("no obstacle is named '" + name + "'");
      return i;
    }
    if (!pyb::isinstance<pyb::int_>(obstacle) || pyb::isinstance<pyb::bool_>(obstacle))
      throw pyb::type_error("obstacle: give its id (int) or its name (str)");
    const int id = obstacle.cast<int>();
    const int i = w.IndexOf(id);
    if (i < 0) {
      std::string ids;
      for (const WorldObstacle& o : w.obstacles())
        ids += (ids.empty() ? "" : ", ") + std::to_string(o.id);
      throw pyb::key_error("no obstacle has id " + std::to_string(id) +
                           " (the world's ids: " + (ids.empty() ? "none" : ids) + ")");
    }
    return i;
  }

  // The stable id of every obstacle, in the order of `obstacles`.
  std::vector<int> ObstacleIds() const {
    std::vector<int> ids;
    for (const WorldObstacle& o : sim_->world().obstacles()) ids.push_back(o.id);
    return ids;
  }

  // Every obstacle's planning sphere now, (k, 4) rows [x, y, z, radius].
  Array Obstacles() const {
    const World& w = sim_->world();
    Array out({static_cast<pyb::ssize_t>(w.num_obstacles()), static_cast<pyb::ssize_t>(4)});
    double* d = out.mutable_data();
    for (int i = 0; i < w.num_obstacles(); ++i) {
      const Obstacle o = w.obstacles()[i].PlanningSphere(sim_->time());
      d[4 * i] = o.center.x();
      d[4 * i + 1] = o.center.y();
      d[4 * i + 2] = o.center.z();
      d[4 * i + 3] = o.radius;
    }
    return out;
  }

 private:
  void CheckRunning() const {
    if (stopped_)
      throw std::runtime_error(
          "the simulation has finished (run() stops its plant); make a new "
          "Simulation to run again");
  }

  std::unique_ptr<Simulation> sim_;
  bool stopped_ = false;
};

}  // namespace

void BindSimulation(pyb::module_& m) {
  pyb::class_<PySimulation>(m, "Simulation",
                            "A scenario running against the simulated plant, one planner cycle "
                            "per step.")
      .def(pyb::init<const PyScenario&, const std::string&>(), pyb::arg("scenario"),
           pyb::arg("plant") = "sim")
      .def("step", &PySimulation::Step, pyb::arg("n") = 1, "Runs n cycles (the GIL released).")
      .def("run", &PySimulation::Run,
           "Runs to the scenario's duration, stops the plant and returns the summary of "
           "`tendril run` as a dict.")
      .def("summary", &PySimulation::Summary, "The summary of the cycles so far.")
      .def_property_readonly("time", [](const PySimulation& s) { return s.sim().time(); })
      .def_property_readonly("cycle", [](const PySimulation& s) { return s.sim().cycle(); })
      .def_property_readonly("total_cycles",
                             [](const PySimulation& s) { return s.sim().TotalCycles(); })
      .def_property_readonly("dt", [](const PySimulation& s) { return s.sim().scenario().sim.dt; })
      .def_property_readonly("robot",
                             [](const PySimulation& s) {
                               return PyRobot{std::make_shared<RobotModel>(s.sim().robot())};
                             })
      .def_property_readonly(
          "q", [](const PySimulation& s) { return FromQ(s.sim().reading().q); },
          "The actuator state the last cycle read [m, rad].")
      .def_property_readonly("tip",
                             [](const PySimulation& s) { return FromVec3(s.sim().reading().tip); })
      .def_property_readonly("target",
                             [](const PySimulation& s) { return FromVec3(s.sim().target()); })
      .def_property_readonly(
          "qdot", [](const PySimulation& s) { return FromQ(s.sim().commanded_qdot()); },
          "The last command [m/s, rad/s].")
      .def_property_readonly("obstacles", &PySimulation::Obstacles,
                             "Every obstacle's planning sphere now, (k, 4) [x, y, z, radius].")
      .def_property_readonly("obstacle_ids", &PySimulation::ObstacleIds,
                             "The stable id of each row of `obstacles` (what the obstacle "
                             "methods take).")
      .def_property_readonly("holding", [](const PySimulation& s) { return s.sim().holding(); })
      .def_property_readonly("faults",
                             [](const PySimulation& s) {
                               pyb::list out;
                               for (const LoggedEvent& f : s.sim().faults()) {
                                 pyb::dict d;
                                 d["name"] = f.name();
                                 d["detail"] = f.detail;
                                 d["at_s"] = f.time_s;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly(
          "planner_output",
          [](const PySimulation& s) { return PlannerOutputDict(s.sim().planner_output()); })
      .def(
          "backbone",
          [](const PySimulation& s, int per_segment) {
            if (per_segment < 1 || per_segment > 1000)
              throw pyb::value_error("per_segment: must be in 1..1000");
            std::vector<Vec3> pts;
            SampleBackbone(s.sim().kinematics(), per_segment, &pts);
            Array out({static_cast<pyb::ssize_t>(pts.size()), static_cast<pyb::ssize_t>(3)});
            for (size_t i = 0; i < pts.size(); ++i)
              std::memcpy(out.mutable_data() + 3 * i, pts[i].data(), 24);
            return out;
          },
          pyb::arg("per_segment") = 10, "The backbone the last cycle planned on (n, 3) [m].")
      .def(
          "hold",
          [](PySimulation& s, const std::string& detail) {
            s.sim().Hold(HoldCause::kOperatorHold, detail);
          },
          pyb::arg("detail") = "held from Python", "Latches HOLD: the command ramps to zero.")
      .def("rearm", [](PySimulation& s) { s.sim().Rearm(); })
      .def(
          "set_target",
          [](PySimulation& s, pyb::handle position, pyb::handle velocity) {
            const Vec3 p = ToVec3(position, "position");
            if (velocity.is_none()) {
              s.sim().world().SetTargetPosition(p);
              return;
            }
            TargetSpec t;
            t.position = p - s.sim().time() * ToVec3(velocity, "velocity");
            t.velocity = ToVec3(velocity, "velocity");
            s.sim().world().SetTarget(t);
          },
          pyb::arg("position"), pyb::arg("velocity") = pyb::none(),
          "The target at `position` now [m], held there or moving on at `velocity` [m/s].")
      .def("param", [](const PySimulation& s,
                       const std::string& k) { return GetParam(s.sim().params(), k); })
      .def("set_param", [](PySimulation& s, const std::string& k,
                           pyb::handle v) { SetParam(&s.sim().params(), k, v); })
      .def_property(
          "params", [](const PySimulation& s) { return s.sim().params(); },
          [](PySimulation& s, const PlannerParams& p) { s.sim().params() = p; })
      .def(
          "move_obstacle",
          [](PySimulation& s, pyb::handle obstacle, pyb::handle position) {
            s.sim().world().Move(s.Index(obstacle), ToVec3(position, "position"), s.sim().time());
          },
          pyb::arg("obstacle"), pyb::arg("position"),
          "Puts the obstacle (its id or name) at `position` now [m].")
      .def(
          "set_obstacle_velocity",
          [](PySimulation& s, pyb::handle obstacle, pyb::handle velocity) {
            s.sim().world().SetVelocity(s.Index(obstacle), ToVec3(velocity, "velocity"),
                                        s.sim().time());
          },
          pyb::arg("obstacle"), pyb::arg("velocity"))
      .def(
          "set_obstacle_radius",
          [](PySimulation& s, pyb::handle obstacle, double r) {
            const int i = s.Index(obstacle);
            if (!(r > 0) || !std::isfinite(r)) throw pyb::value_error("radius: must be > 0 [m]");
            const WorldObstacle& o = s.sim().world().obstacles()[i];
            if (!RadiusOf(o.shape)) {  // World::SetRadius would leave it as it is
              throw pyb::value_error("radius: obstacle " + std::to_string(o.id) + " is a " +
                                     ObstacleKindName(o.kind()) + ", which has no radius");
            }
            s.sim().world().SetRadius(i, r);
          },
          pyb::arg("obstacle"), pyb::arg("radius"))
      .def(
          "add_sphere",
          [](PySimulation& s, pyb::handle center, double radius, pyb::handle velocity) {
            WorldObstacle o = SphereFrom(center, radius, velocity);
            o.time = s.sim().time();
            World& w = s.sim().world();
            return w.obstacles()[w.Add(o)].id;
          },
          pyb::arg("center"), pyb::arg("radius"), pyb::arg("velocity") = pyb::none(),
          "Adds a sphere at `center` now; returns its stable id.")
      .def(
          "remove_obstacle",
          [](PySimulation& s, pyb::handle obstacle) { s.sim().world().Remove(s.Index(obstacle)); },
          pyb::arg("obstacle"), "Removes the obstacle (its id or name).")
      .def(
          "world_obstacles",
          [](const PySimulation& s) {
            pyb::list out;
            for (int i = 0; i < s.sim().world().num_obstacles(); ++i)
              out.append(ObstacleDict(s.sim().world().ObstacleAt(i, s.sim().time())));
            return out;
          },
          "Every obstacle of the world described now (kind, center, velocity, ...).")
      .def(
          "to_scenario",
          [](const PySimulation& s) {
            return PyScenario{s.sim().world().ToScenario(s.sim().scenario(), s.sim().time())};
          },
          "The world now as a scenario whose t = 0 is now (what the GUI saves).");
}

}  // namespace tendril::py
