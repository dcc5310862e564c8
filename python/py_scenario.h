// The Python Scenario (a scenario file, editable before a Simulation copies it) and the dict
// form of a PlannerOutput, shared by plan_step and Simulation.
#pragma once

#include <pybind11/pybind11.h>

#include "core/planner/planner.h"
#include "core/world/scenario.h"

namespace tendril::py {

struct PyScenario {
  Scenario sc;
};

// Scenario (py_scenario.cc).
void BindScenarioClass(pybind11::module_& m);
// Every field of `o` (qdot, w, min_rho, the PSPs' diagnostics, ...).
pybind11::dict PlannerOutputDict(const PlannerOutput& o);
// An obstacle as a dict: id, kind, center, velocity, and its shape by the scenario keys of its
// kind (a sphere: radius, mesh; a capsule: a, b, radius; a box: size; a mesh: mesh, scale; a
// point set: radius, points when from a file).
pybind11::dict ObstacleDict(const WorldObstacle& o);
// A static sphere, or one moving at `velocity` (None: static), checked.
WorldObstacle SphereFrom(pybind11::handle center, double radius, pybind11::handle velocity);

}  // namespace tendril::py
