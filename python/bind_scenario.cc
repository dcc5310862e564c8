// Planner parameters by key through the parameter table (core/planner/param_table.h), scenarios
// (docs/CONVENTIONS.md, Scenario and robot files) and one planning step.
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>

#include "core/planner/param_table.h"
#include "core/planner/planner.h"
#include "core/world/scenario.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "python/py_scenario.h"

namespace tendril::py {
namespace {

const ParamRow& Row(const std::string& key) {
  std::string names;
  for (const ParamRow& row : PlannerParamTable()) {
    if (key == row.name) return row;
    names += std::string(names.empty() ? "" : ", ") + row.name;
  }
  throw pyb::key_error("unknown planner parameter '" + key + "' (one of " + names + ")");
}

pyb::dict ParamsDict(const PlannerParams& p) {
  pyb::dict d;
  for (const ParamRow& row : PlannerParamTable()) d[row.name] = GetParam(p, row.name);
  return d;
}

}  // namespace

pyb::object GetParam(const PlannerParams& p, const std::string& key) {
  const ParamRow& row = Row(key);
  switch (row.kind) {
    case ParamKind::kReal:
      return pyb::float_(p.*row.real);
    case ParamKind::kInteger:
      return pyb::int_(p.*row.integer);
    case ParamKind::kChoice:
      return pyb::str(row.choice->names[row.choice->get(p)]);
  }
  return pyb::none();
}

void SetParam(PlannerParams* p, const std::string& key, pyb::handle value) {
  const ParamRow& row = Row(key);
  if (row.kind == ParamKind::kChoice) {
    if (!pyb::isinstance<pyb::str>(value) && !pyb::isinstance<pyb::bool_>(value))
      throw pyb::type_error("'" + key + "' must be one of " + row.ChoiceList());
    std::string name = pyb::isinstance<pyb::bool_>(value)
                           ? row.choice->names[value.cast<bool>() ? 1 : 0]
                           : value.cast<std::string>();
    if (!row.SetChoice(name, p))
      throw pyb::value_error("'" + key + "' must be one of " + row.ChoiceList() + ", got '" + name +
                             "'");
    return;
  }
  if (pyb::isinstance<pyb::bool_>(value) || pyb::isinstance<pyb::str>(value) ||
      !(pyb::isinstance<pyb::float_>(value) || pyb::isinstance<pyb::int_>(value) ||
        PyNumber_Check(value.ptr())))
    throw pyb::type_error("'" + key + "' must be a number");
  const double v = value.cast<double>();
  if (row.kind == ParamKind::kInteger && v != std::floor(v))
    throw pyb::value_error("'" + key + "' must be an integer, got " + std::to_string(v));
  if (!std::isfinite(v) || !row.InRange(v)) throw pyb::value_error(row.RangeMessage());
  if (row.kind == ParamKind::kInteger)
    p->*row.integer = static_cast<int>(v);
  else
    p->*row.real = v;
}

namespace {

// (k, 4) rows [x, y, z, radius] as sphere obstacles.
std::vector<Obstacle> ToSpheres(pyb::handle obj, const char* name) {
  std::vector<Obstacle> out;
  if (obj.is_none()) return out;
  const long shape[2] = {-1, 4};
  const Array a =
      CheckedArray(obj, name, 2, shape, [] { return std::string("rows x, y, z, radius [m]"); });
  for (pyb::ssize_t i = 0; i < a.shape(0); ++i) {
    const double* r = a.data() + 4 * i;
    if (!(r[3] > 0))
      throw pyb::value_error(std::string(name) + ": row " + std::to_string(i) +
                             ": the radius must be > 0");
    out.push_back({Vec3(r[0], r[1], r[2]), r[3]});
  }
  return out;
}

pyb::dict PspDict(const PspDiagnostics* d, int n) {
  Array pos({static_cast<pyb::ssize_t>(n), static_cast<pyb::ssize_t>(3)});
  Array vrep({static_cast<pyb::ssize_t>(n), static_cast<pyb::ssize_t>(3)});
  pyb::array_t<int> seg(n), active(n);
  Array xi(n), rho(n), damping(n);
  for (int i = 0; i < n; ++i) {
    std::memcpy(pos.mutable_data() + 3 * i, d[i].position.data(), 24);
    std::memcpy(vrep.mutable_data() + 3 * i, d[i].v_rep.data(), 24);
    seg.mutable_data()[i] = d[i].segment;
    active.mutable_data()[i] = d[i].active;
    xi.mutable_data()[i] = d[i].xi;
    rho.mutable_data()[i] = d[i].min_rho;
    damping.mutable_data()[i] = d[i].damping;
  }
  pyb::dict out;
  out["segment"] = seg;
  out["xi"] = xi;
  out["position"] = pos;
  out["min_rho"] = rho;
  out["active"] = active;
  out["v_rep"] = vrep;
  out["damping"] = damping;
  return out;
}

}  // namespace

pyb::dict PlannerOutputDict(const PlannerOutput& o) {
  pyb::dict d;
  d["qdot"] = FromQ(o.qdot);
  d["qdot_limit"] = FromQ(o.qdot_limit);
  d["v_att"] = FromVec3(o.v_att);
  d["w"] = o.w;
  d["tip_damping"] = o.tip_damping;
  d["tip_condition"] = o.tip_condition;
  d["slowdown_scale"] = o.slowdown_scale;
  d["local_minimum"] = o.local_minimum;
  d["escaping"] = o.escaping;
  d["v_escape"] = FromVec3(o.v_escape);
  d["active_repulsions"] = o.active_repulsions;
  d["penetrating"] = o.penetrating;
  d["min_rho"] = o.min_rho;
  d["num_obstacles"] = o.num_obstacles;
  d["valid"] = o.valid;
  d["psps"] = PspDict(o.psps.data(), o.num_psps);
  d["num_closest_psps"] = o.num_closest_psps;
  d["closest_psps"] = PspDict(o.closest_psps.data(), o.num_closest_diag);
  return d;
}

namespace {

pyb::dict PlanStepPy(const PyRobot& r, const PlannerParams& params, pyb::handle q_obj,
                     pyb::handle tip_obj, pyb::handle target_obj, pyb::handle obstacles_obj,
                     double dt, PlannerMemory* memory) {
  const RobotModel& m = *r.model;
  const VecQ q = ToQ(m, q_obj);
  const std::vector<Obstacle> spheres = ToSpheres(obstacles_obj, "obstacles");
  if (!(dt > 0 && dt <= 1)) throw pyb::value_error("dt: must be in (0, 1] s");
  PlannerInput in;
  in.q = &q;
  in.tip_measured = ToVec3(tip_obj, "tip");
  in.target = ToVec3(target_obj, "target");
  in.obstacles = spheres.data();
  in.num_obstacles = static_cast<int>(spheres.size());
  in.dt = dt;
  PlannerWorkspace ws(m, std::max<int>(1, spheres.size()));
  PlanStep(m, params, in, &ws, memory);
  return PlannerOutputDict(ws.out);
}

}  // namespace

void BindScenario(pyb::module_& m) {
  pyb::class_<PlannerParams>(m, "PlannerParams",
                             "The planner's parameters, by the keys of the parameter table "
                             "(docs/CONVENTIONS.md, Scenario and robot files).")
      .def(pyb::init<>(), "Table I's defaults.")
      .def("__getitem__",
           [](const PlannerParams& p, const std::string& k) { return GetParam(p, k); })
      .def("__setitem__",
           [](PlannerParams& p, const std::string& k, pyb::handle v) { SetParam(&p, k, v); })
      .def("keys",
           [](const PlannerParams&) {
             std::vector<std::string> keys;
             for (const ParamRow& row : PlannerParamTable()) keys.push_back(row.name);
             return keys;
           })
      .def("to_dict", &ParamsDict)
      .def("copy", [](const PlannerParams& p) { return PlannerParams(p); })
      .def(
          "describe_changes",
          [](const PlannerParams& p, const PlannerParams& after) {
            return DescribeParamChanges(p, after);
          },
          "'k 5 -> 2.5, ...': what differs from this to `after`.")
      .def("to_yaml", &PlannerParamsToYaml, "A scenario's `planner:` flow map.")
      .def_static("from_yaml", &PlannerParamsFromYaml, pyb::arg("text"),
                  pyb::arg("origin") = "<string>")
      .def("__repr__", [](const PlannerParams& p) {
        return "<tendril.PlannerParams " + PlannerParamsToYaml(p) + ">";
      });

  m.def(
      "param_table",
      []() {
        pyb::list out;
        for (const ParamRow& row : PlannerParamTable()) {
          pyb::dict d;
          d["name"] = row.name;
          d["unit"] = row.unit;
          d["tooltip"] = row.tooltip;
          d["range"] = row.kind == ParamKind::kChoice ? row.ChoiceList() : row.RangeMessage();
          out.append(d);
        }
        return out;
      },
      "Every planner parameter: name, unit, tooltip and valid range.");

  pyb::class_<PlannerMemory>(m, "PlannerMemory",
                             "The local-minimum detector's state carried between plan_step calls.")
      .def(pyb::init<>())
      .def_readonly("local_minimum_events", &PlannerMemory::local_minimum_events);

  m.def("plan_step", &PlanStepPy, pyb::arg("robot"), pyb::arg("params"), pyb::arg("q"),
        pyb::arg("tip"), pyb::arg("target"), pyb::arg("obstacles") = pyb::none(),
        pyb::arg("dt") = 0.001, pyb::arg("memory") = nullptr,
        "One PlanStep: qdot and the diagnostics of PlannerOutput. obstacles: (k, 4) spheres "
        "[x, y, z, radius] [m].");

  BindScenarioClass(m);
}

}  // namespace tendril::py
