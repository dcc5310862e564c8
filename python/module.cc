// The `tendril` Python module (docs/PYTHON.md): the core API in the model/data style (one
// immutable Robot, per-call workspaces), numpy arrays in and out, the GIL released in every
// call that runs more than a cycle. Input errors raise ConfigError (a ValueError: the app's
// "file:line: what is wrong"), ValueError or TypeError (the argument and the expected shape).
#include <pybind11/pybind11.h>

#include "core/base/config_error.h"
#include "python/bindings.h"

PYBIND11_MODULE(tendril, m) {
  namespace pyb = pybind11;
  m.doc() =
      "Tendril: kinematics, planner, simulation, recordings and reach studies of "
      "tendon-driven continuum arms (docs/PYTHON.md).";
  m.attr("__version__") = TENDRIL_VERSION;
  pyb::register_exception<tendril::ConfigError>(m, "ConfigError", PyExc_ValueError);
  tendril::py::BindModel(m);
  tendril::py::BindScenario(m);
  tendril::py::BindSimulation(m);
  tendril::py::BindRecord(m);
}
