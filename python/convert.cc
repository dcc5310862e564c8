#include "python/convert.h"

#include <cmath>
#include <cstring>
#include <sstream>

namespace tendril::py {
namespace {

std::string ShapeText(int ndim, const long* shape) {
  std::ostringstream os;
  os << "(";
  for (int i = 0; i < ndim; ++i) {
    if (i) os << ", ";
    if (shape[i] < 0)
      os << "k";
    else
      os << shape[i];
  }
  os << (ndim == 1 ? ",)" : ")");
  return os.str();
}

std::string ShapeOf(const pyb::array& a) {
  std::ostringstream os;
  os << "(";
  for (pyb::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

}  // namespace

Array CheckedArray(pyb::handle obj, const char* name, int ndim, const long* shape,
                   const std::function<std::string()>& what) {
  const auto expected = [&] {
    return "an array of real numbers of shape " + ShapeText(ndim, shape) +
           (what ? " (" + what() + ")" : std::string());
  };
  if (obj.is_none())
    throw pyb::type_error(std::string(name) + ": expected " + expected() + ", got None");
  pyb::array raw = pyb::array::ensure(obj);
  if (!raw) {
    PyErr_Clear();
    throw pyb::type_error(std::string(name) + ": expected " + expected() + ", got " +
                          std::string(pyb::str(pyb::type::handle_of(obj).attr("__name__"))));
  }
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw pyb::type_error(std::string(name) + ": expected " + expected() + ", got dtype " +
                          std::string(pyb::str(raw.dtype())));
  }
  bool shape_ok = raw.ndim() == ndim;
  for (int i = 0; shape_ok && i < ndim; ++i) shape_ok = shape[i] < 0 || raw.shape(i) == shape[i];
  if (!shape_ok) {
    throw pyb::value_error(std::string(name) + ": expected " + expected() + ", got shape " +
                           ShapeOf(raw));
  }
  Array a = Array::ensure(raw);
  if (!a) throw pyb::error_already_set();
  const double* d = a.data();
  for (pyb::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(d[i])) {
      std::ostringstream os;
      os << name << ": entry " << i << " is " << d[i] << "; every entry must be finite";
      throw pyb::value_error(os.str());
    }
  }
  return a;
}

VecQ ToQ(const RobotModel& model, pyb::handle obj, const char* name) {
  const long shape[1] = {model.dof()};
  const Array a = CheckedArray(obj, name, 1, shape, [&] {
    return "robot '" + model.name + "' has " + std::to_string(model.dof()) + " actuators";
  });
  VecQ q(model.dof());
  std::memcpy(q.data(), a.data(), sizeof(double) * model.dof());
  return q;
}

Vec3 ToVec3(pyb::handle obj, const char* name) {
  const long shape[1] = {3};
  const Array a = CheckedArray(obj, name, 1, shape, [] { return std::string("x, y, z"); });
  return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

double ToFinite(pyb::handle obj, const char* name) {
  double v = 0;
  try {
    v = obj.cast<double>();
  } catch (const pyb::cast_error&) {
    throw pyb::type_error(std::string(name) + ": expected a number");
  }
  if (!std::isfinite(v)) throw pyb::value_error(std::string(name) + ": must be finite");
  return v;
}

Array FromVector(const double* v, long n) {
  Array a(n);
  std::memcpy(a.mutable_data(), v, sizeof(double) * n);
  return a;
}

Array FromVec3(const Vec3& v) { return FromVector(v.data(), 3); }
Array FromQ(const VecQ& q) { return FromVector(q.data(), q.size()); }

}  // namespace tendril::py
