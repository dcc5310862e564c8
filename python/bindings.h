// The parts of the `tendril` Python module (docs/PYTHON.md), one function per part, called by
// module.cc in this order: later parts use the classes of earlier ones.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>

#include "core/model/robot_model.h"
#include "core/planner/planner_params.h"

namespace tendril::py {

// The Python Robot: one immutable model shared by everything made from it.
struct PyRobot {
  std::shared_ptr<const RobotModel> model;
};

// Robot, fk, backbone, jacobian, fk_many (bind_model.cc).
void BindModel(pybind11::module_& m);
// PlannerParams, Scenario, plan_step, PlannerMemory (bind_scenario.cc).
void BindScenario(pybind11::module_& m);
// Simulation (bind_simulation.cc).
void BindSimulation(pybind11::module_& m);
// read_recording, reach tasks and their records (bind_record.cc).
void BindRecord(pybind11::module_& m);

// A parameter of the table by its name (python/bind_scenario.cc): the value as float, int or
// str; set raises ValueError with the table's range message.
pybind11::object GetParam(const PlannerParams& p, const std::string& key);
void SetParam(PlannerParams* p, const std::string& key, pybind11::handle value);

}  // namespace tendril::py
