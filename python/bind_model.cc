// Robot and its kinematics (docs/CONVENTIONS.md, Kinematics): per-call workspaces on the stack,
// nothing shared but the immutable model.
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>

#include "core/model/kinematics.h"
#include "python/bindings.h"
#include "python/convert.h"

namespace tendril::py {
namespace {

PyRobot LoadRobot(const std::string& name_or_path) {
  PyRobot r;
  r.model = std::make_shared<const RobotModel>(LoadRobotModel(name_or_path));
  return r;
}

pyb::list Segments(const RobotModel& m) {
  pyb::list out;
  for (const SegmentSpec& s : m.segments) {
    pyb::dict d;
    d["tendon_radius"] = s.tendon_radius;
    d["normal_length"] = s.normal_length;
    d["max_strain"] = s.max_strain;
    d["tendon_offset"] = s.tendon_offset;
    d["body_radius"] = s.body_radius;
    d["min_length"] = s.MinLength();
    d["max_length"] = s.MaxLength();
    out.append(d);
  }
  return out;
}

// Lower and upper bounds of every actuator: the base unbounded, tendons within (1 -+ zeta) L.
pyb::tuple Bounds(const RobotModel& m) {
  Array lo(m.dof()), hi(m.dof());
  double* l = lo.mutable_data();
  double* h = hi.mutable_data();
  for (int i = 0; i < kBaseDof; ++i) {
    const bool locked = m.base_locked[i];
    l[i] = locked ? m.base_pose[i] : -HUGE_VAL;
    h[i] = locked ? m.base_pose[i] : HUGE_VAL;
  }
  for (int s = 0; s < m.num_segments(); ++s) {
    for (int j = 0; j < 3; ++j) {
      l[kBaseDof + 3 * s + j] = m.segments[s].MinLength();
      h[kBaseDof + 3 * s + j] = m.segments[s].MaxLength();
    }
  }
  return pyb::make_tuple(lo, hi);
}

void CheckSegment(const RobotModel& m, int segment, double xi) {
  if (segment < 0 || segment >= m.num_segments()) {
    throw pyb::index_error("segment: " + std::to_string(segment) + " is not in 0.." +
                           std::to_string(m.num_segments() - 1));
  }
  if (!(xi >= 0 && xi <= 1)) throw pyb::value_error("xi: must be in [0, 1]");
}

Array Fk(const PyRobot& r, pyb::handle q_obj) {
  const VecQ q = ToQ(*r.model, q_obj);
  KinematicsWorkspace ws;
  UpdateKinematics(*r.model, q, &ws);
  return FromVec3(ws.frame_o[r.model->num_segments()]);
}

Array Backbone(const PyRobot& r, pyb::handle q_obj, int per_segment) {
  if (per_segment < 1 || per_segment > 1000)
    throw pyb::value_error("per_segment: must be in 1..1000, got " + std::to_string(per_segment));
  const VecQ q = ToQ(*r.model, q_obj);
  KinematicsWorkspace ws;
  UpdateKinematics(*r.model, q, &ws);
  std::vector<Vec3> points;
  SampleBackbone(ws, per_segment, &points);
  Array out({static_cast<pyb::ssize_t>(points.size()), static_cast<pyb::ssize_t>(3)});
  double* d = out.mutable_data();
  for (size_t i = 0; i < points.size(); ++i) std::memcpy(d + 3 * i, points[i].data(), 24);
  return out;
}

pyb::tuple PointJacobianOf(const PyRobot& r, pyb::handle q_obj, int segment, double xi) {
  const RobotModel& m = *r.model;
  if (segment < 0) segment += m.num_segments();
  CheckSegment(m, segment, xi);
  const VecQ q = ToQ(m, q_obj);
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  Vec3 p;
  Jac3 J(3, m.dof());
  PointJacobian(m, ws, segment, xi, &p, &J);
  Array out({static_cast<pyb::ssize_t>(3), static_cast<pyb::ssize_t>(m.dof())});
  double* d = out.mutable_data();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < m.dof(); ++j) d[i * m.dof() + j] = J(i, j);
  return pyb::make_tuple(FromVec3(p), out);
}

// k tips of a (k, dof) array; the GIL is released while they are computed.
Array FkMany(const PyRobot& r, pyb::handle Q_obj) {
  const RobotModel& m = *r.model;
  const long shape[2] = {-1, m.dof()};
  const Array Q = CheckedArray(Q_obj, "Q", 2, shape, [&] {
    return "k configurations of robot '" + m.name + "''s " + std::to_string(m.dof()) + " actuators";
  });
  const pyb::ssize_t k = Q.shape(0);
  Array out({k, static_cast<pyb::ssize_t>(3)});
  const double* in = Q.data();
  double* o = out.mutable_data();
  {
    pyb::gil_scoped_release release;
    KinematicsWorkspace ws;
    VecQ q(m.dof());
    const int n = m.num_segments();
    for (pyb::ssize_t i = 0; i < k; ++i) {
      std::memcpy(q.data(), in + i * m.dof(), sizeof(double) * m.dof());
      UpdateKinematics(m, q, &ws);
      std::memcpy(o + 3 * i, ws.frame_o[n].data(), 24);
    }
  }
  return out;
}

}  // namespace

void BindModel(pyb::module_& m) {
  pyb::class_<PyRobot>(m, "Robot",
                       "A continuum arm's fixed description (config/robots/*.yaml); immutable.")
      .def_static("load", &LoadRobot, pyb::arg("name_or_path"),
                  "A robot of config/robots by name, or a robot file. Raises tendril.ConfigError "
                  "'file:line: what is wrong'.")
      .def_property_readonly("name", [](const PyRobot& r) { return r.model->name; })
      .def_property_readonly("dof", [](const PyRobot& r) { return r.model->dof(); })
      .def_property_readonly("num_segments",
                             [](const PyRobot& r) { return r.model->num_segments(); })
      .def_property_readonly("segments", [](const PyRobot& r) { return Segments(*r.model); })
      .def_property_readonly(
          "base_pose", [](const PyRobot& r) { return FromVector(r.model->base_pose.data(), 6); })
      .def_property_readonly("base_locked",
                             [](const PyRobot& r) {
                               return std::vector<bool>(r.model->base_locked.begin(),
                                                        r.model->base_locked.end());
                             })
      .def_property_readonly("limits",
                             [](const PyRobot& r) {
                               pyb::dict d;
                               d["tendon_speed"] = r.model->limits.tendon_speed;
                               d["base_linear_speed"] = r.model->limits.base_linear_speed;
                               d["base_angular_speed"] = r.model->limits.base_angular_speed;
                               return d;
                             })
      .def_property_readonly("nominal_length",
                             [](const PyRobot& r) { return r.model->NominalLength(); })
      .def(
          "neutral_q", [](const PyRobot& r) { return FromQ(r.model->NeutralQ()); },
          "q with the base at base_pose and every tendon at its normal length (straight arm).")
      .def(
          "bounds", [](const PyRobot& r) { return Bounds(*r.model); },
          "(lower, upper) of every actuator: tendons within (1 -+ max_strain) L, the base free "
          "unless locked.")
      .def("actuator_names",
           [](const PyRobot& r) {
             std::vector<std::string> names;
             for (const char* b : kBaseDofNames) names.push_back(std::string("base_") + b);
             for (int s = 0; s < r.model->num_segments(); ++s)
               for (int j = 0; j < 3; ++j)
                 names.push_back("l" + std::to_string(s + 1) + std::to_string(j + 1));
             return names;
           })
      .def("__repr__", [](const PyRobot& r) {
        return "<tendril.Robot '" + r.model->name +
               "': " + std::to_string(r.model->num_segments()) + " segments, dof " +
               std::to_string(r.model->dof()) + ">";
      });

  m.def("fk", &Fk, pyb::arg("robot"), pyb::arg("q"), "Tip position (3,) of q (dof,) [m].");
  m.def("backbone", &Backbone, pyb::arg("robot"), pyb::arg("q"), pyb::arg("per_segment") = 10,
        "Backbone points (per_segment * segments + 1, 3), base first [m].");
  m.def(
      "jacobian",
      [](const PyRobot& r, pyb::handle q, int segment, double xi) -> pyb::object {
        const pyb::tuple position_and_jacobian = PointJacobianOf(r, q, segment, xi);
        return position_and_jacobian[1];
      },
      pyb::arg("robot"), pyb::arg("q"), pyb::arg("segment") = -1, pyb::arg("xi") = 1.0,
      "Positional Jacobian (3, dof) of the backbone point at xi of `segment` (default: the tip).");
  m.def("point", &PointJacobianOf, pyb::arg("robot"), pyb::arg("q"), pyb::arg("segment"),
        pyb::arg("xi"), "(position (3,), Jacobian (3, dof)) of a backbone point.");
  m.def("fk_many", &FkMany, pyb::arg("robot"), pyb::arg("Q"),
        "Tips (k, 3) of the k configurations Q (k, dof); releases the GIL.");
}

}  // namespace tendril::py
