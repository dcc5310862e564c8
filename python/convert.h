// numpy arrays in and out of the Python module (docs/PYTHON.md): every array argument is checked
// for its dtype (real numbers), its shape and finite values, and a bad one raises TypeError or
// ValueError naming the argument and what was expected.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <functional>
#include <string>

#include "core/base/types.h"
#include "core/model/robot_model.h"

namespace tendril::py {

namespace pyb = pybind11;
using Array = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;

// `obj` as a C-contiguous float64 array of `ndim` dimensions whose sizes are `shape` (-1: any),
// its entries finite. `name` and `what()` ("robot 'x' has 15 actuators", asked only for a
// message) name it in the message.
Array CheckedArray(pyb::handle obj, const char* name, int ndim, const long* shape,
                   const std::function<std::string()>& what = nullptr);
// An actuator vector of `model` (shape (dof,)).
VecQ ToQ(const RobotModel& model, pyb::handle obj, const char* name = "q");
// A point or vector in 3-D (shape (3,)).
Vec3 ToVec3(pyb::handle obj, const char* name);
// A finite number.
double ToFinite(pyb::handle obj, const char* name);

// Copies out of the core types.
Array FromVector(const double* v, long n);
Array FromVec3(const Vec3& v);
Array FromQ(const VecQ& q);

}  // namespace tendril::py
