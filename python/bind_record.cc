// Recordings read into numpy (core/record's reader, so a file cut short reads to its last whole
// cycle as in the app) and the reach benchmark's tasks and records (core/loop/reach_record.h).
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/loop/reach_record.h"
#include "core/record/recording.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "python/py_scenario.h"

namespace tendril::py {
namespace {

pyb::array_t<double> Filled(std::vector<pyb::ssize_t> shape, double value) {
  pyb::array_t<double> a(shape);
  std::fill(a.mutable_data(), a.mutable_data() + a.size(), value);
  return a;
}

// Cycles as arrays; q and qdot padded with NaN beyond a part's dof, obstacles beyond a cycle's.
pyb::dict Cycles(const Recording& rec) {
  const auto n = static_cast<pyb::ssize_t>(rec.cycles.size());
  pyb::ssize_t dof = 0, k = 0;
  for (const RecordedCycle& c : rec.cycles) {
    dof = std::max<pyb::ssize_t>(dof, c.q.size());
    k = std::max<pyb::ssize_t>(k, c.obstacles.size());
  }
  auto t = Filled({n}, 0), w = Filled({n}, 0), rho = Filled({n}, 0);
  auto q = Filled({n, dof}, NAN), qdot = Filled({n, dof}, NAN);
  auto tip = Filled({n, 3}, 0), target = Filled({n, 3}, 0), obs = Filled({n, k, 4}, NAN);
  auto axis = Filled({n, 3}, NAN);
  pyb::array_t<int> active(n), nobs(n), part(n), ids({n, k});
  pyb::array_t<bool> hold(n);
  double *pt = t.mutable_data(), *pw = w.mutable_data(), *prho = rho.mutable_data();
  double *pq = q.mutable_data(), *pqd = qdot.mutable_data(), *ptip = tip.mutable_data();
  double *ptg = target.mutable_data(), *pob = obs.mutable_data();
  const RecordedObstacleTable* ids_of = nullptr;
  std::vector<int> sphere_ids;
  for (pyb::ssize_t i = 0; i < n; ++i) {
    const RecordedCycle& c = rec.cycles[i];
    pt[i] = c.time;
    pw[i] = c.w;
    prho[i] = c.min_rho;
    std::memcpy(pq + i * dof, c.q.data(), sizeof(double) * c.q.size());
    std::memcpy(pqd + i * dof, c.qdot.data(), sizeof(double) * c.qdot.size());
    std::memcpy(ptip + 3 * i, c.tip.data(), 24);
    std::memcpy(ptg + 3 * i, c.target.data(), 24);
    if (c.tip_axis_measured) std::memcpy(axis.mutable_data() + 3 * i, c.tip_axis.data(), 24);
    for (size_t j = 0; j < c.obstacles.size(); ++j) {
      double* o = pob + (i * k + j) * 4;
      std::memcpy(o, c.obstacles[j].center.data(), 24);
      o[3] = c.obstacles[j].radius;
    }
    // The spheres' stable ids: the table's sphere-kind obstacles in order, else 0, 1, ...
    const RecordedObstacleTable* table = rec.TableAt(i);
    if (table != ids_of) {
      ids_of = table;
      sphere_ids.clear();
      if (table)
        for (const WorldObstacle& o : table->obstacles)
          if (o.kind() == ObstacleKind::kSphere) sphere_ids.push_back(o.id);
    }
    for (pyb::ssize_t j = 0; j < k; ++j) {
      const bool present = j < static_cast<pyb::ssize_t>(c.obstacles.size());
      ids.mutable_data()[i * k + j] =
          !present
              ? -1
              : (table ? (j < static_cast<pyb::ssize_t>(sphere_ids.size()) ? sphere_ids[j] : -1)
                       : static_cast<int>(j));
    }
    active.mutable_data()[i] = c.active_repulsions;
    nobs.mutable_data()[i] = static_cast<int>(c.obstacles.size());
    part.mutable_data()[i] = static_cast<int>(rec.ScenarioIndexOf(i));
    hold.mutable_data()[i] = c.hold;
  }
  pyb::dict d;
  d["t"] = t;
  d["q"] = q;
  d["qdot"] = qdot;
  d["tip"] = tip;
  // The tracker coil's axis in the cycles that measured one (record type 12), else NaN.
  d["tip_axis"] = axis;
  d["target"] = target;
  d["tip_error"] = pyb::module_::import("numpy").attr("linalg").attr("norm")(
      tip.attr("__sub__")(target), pyb::arg("axis") = 1);
  d["obstacles"] = obs;
  d["num_obstacles"] = nobs;
  d["obstacle_ids"] = ids;
  d["w"] = w;
  d["min_rho"] = rho;
  d["active_repulsions"] = active;
  d["hold"] = hold;
  d["part"] = part;
  return d;
}

pyb::dict ReadRecording(const std::string& path) {
  Recording rec;
  {
    pyb::gil_scoped_release release;
    rec = LoadRecording(path);
  }
  pyb::dict d = Cycles(rec);
  pyb::list events;
  for (const RecordedEvent& e : rec.events) {
    pyb::dict ev;
    ev["time"] = e.time;
    ev["kind"] = e.kind;
    ev["detail"] = e.detail;
    ev["cycle"] = e.cycle_index;
    events.append(ev);
  }
  d["events"] = events;
  pyb::dict header;
  header["version"] = rec.header.version;
  header["robot"] = rec.header.robot;
  header["scenario"] = rec.header.scenario;
  header["planner"] = rec.header.planner;
  header["build"] = rec.header.build;
  header["dof"] = rec.header.dof;
  header["dt"] = rec.header.dt;
  header["scenario_yaml"] = rec.header.scenario_yaml;
  d["header"] = header;
  pyb::list parts;
  for (const RecordedScenario& s : rec.scenarios) {
    pyb::dict p;
    p["first_cycle"] = s.first_cycle;
    p["time"] = s.time;
    p["name"] = s.name;
    p["robot"] = s.robot;
    p["dof"] = s.dof;
    p["yaml"] = s.yaml;
    parts.append(p);
  }
  d["parts"] = parts;
  pyb::list tables;
  for (const RecordedObstacleTable& t : rec.tables) {
    pyb::dict td;
    td["first_cycle"] = t.first_cycle;
    td["time"] = t.time;
    pyb::list obstacles;
    for (const WorldObstacle& o : t.obstacles) obstacles.append(ObstacleDict(o));
    td["obstacles"] = obstacles;
    tables.append(td);
  }
  d["obstacle_tables"] = tables;
  d["truncated"] = rec.truncated;
  d["corrupt_block_at"] = rec.corrupt_block_at;  // -1: none (docs/CONVENTIONS.md, Recordings)
  d["warning"] = rec.warning;
  return d;
}

// A reach task with the numbers it was made from, so that it pickles as (k, seed).
struct PyReachTask {
  long long k = 0;
  long long seed = 0;
  ReachTask task;
};

const Scenario& ReachBase() {
  static const Scenario base = ReachBaseScenario();
  return base;
}

PyReachTask MakeTask(long long k, long long seed) {
  if (k < 1 || k > 1000000) throw pyb::value_error("k: must be in 1..1000000");
  if (seed < 0) throw pyb::value_error("seed: must be >= 0");
  PyReachTask t;
  t.k = k;
  t.seed = seed;
  pyb::gil_scoped_release release;
  t.task = ReachTaskOfSeed(ReachBase(), seed, k);
  return t;
}

ReachMode ModeNamed(const std::string& name) {
  std::string names;
  for (ReachMode m : AllReachModes()) {
    if (name == ReachModeName(m)) return m;
    names += std::string(names.empty() ? "" : ", ") + ReachModeName(m);
  }
  throw pyb::value_error("mode: must be one of " + names + ", got '" + name + "'");
}

pyb::dict RecordDict(const ReachRecord& r) {
  pyb::dict d;
  d["task"] = r.task;
  d["mode"] = r.mode;
  d["reached"] = r.reached;
  d["contact"] = r.contact;
  d["final_error_mm"] = r.final_error_mm;
  d["time_to_reach_s"] = r.time_to_reach_s;
  d["plan_ms"] = r.plan_ms;
  return d;
}

ReachRecord RecordOf(pyb::handle obj) {
  ReachRecord r;
  try {
    const pyb::dict d = pyb::reinterpret_borrow<pyb::dict>(obj);
    r.task = d["task"].cast<long long>();
    r.mode = d["mode"].cast<std::string>();
    r.reached = d["reached"].cast<bool>();
    r.contact = d["contact"].cast<bool>();
    r.final_error_mm = d["final_error_mm"].cast<double>();
    r.time_to_reach_s = d["time_to_reach_s"].cast<double>();
    r.plan_ms = d["plan_ms"].cast<std::vector<double>>();
  } catch (const pyb::error_already_set& e) {
    throw pyb::value_error(std::string("a reach record is a dict with task, mode, reached, "
                                       "contact, final_error_mm, time_to_reach_s, plan_ms: ") +
                           e.what());
  } catch (const pyb::cast_error& e) {
    throw pyb::value_error(std::string("a reach record's field has the wrong type: ") + e.what());
  }
  return r;
}

}  // namespace

void BindRecord(pyb::module_& m) {
  m.def("read_recording", &ReadRecording, pyb::arg("path"),
        "A recording (`tendril run --record`, the GUI's, the prototype's) as numpy arrays per "
        "cycle and the event list. Raises tendril.ConfigError for a foreign or corrupt file; a "
        "file cut short reads to its last whole cycle ('truncated', 'warning').");

  pyb::class_<PyReachTask>(m, "ReachTask", "Task k of seed S of the reach benchmark.")
      .def_readonly("k", &PyReachTask::k)
      .def_readonly("seed", &PyReachTask::seed)
      .def_property_readonly("start", [](const PyReachTask& t) { return FromQ(t.task.start); })
      .def_property_readonly("goal", [](const PyReachTask& t) { return FromQ(t.task.goal); })
      .def_property_readonly("target", [](const PyReachTask& t) { return FromVec3(t.task.target); })
      .def_property_readonly("start_tip",
                             [](const PyReachTask& t) { return FromVec3(t.task.start_tip); })
      .def_property_readonly(
          "obstacles",
          [](const PyReachTask& t) {
            Array a(
                {static_cast<pyb::ssize_t>(t.task.obstacles.size()), static_cast<pyb::ssize_t>(4)});
            for (size_t i = 0; i < t.task.obstacles.size(); ++i) {
              std::memcpy(a.mutable_data() + 4 * i, t.task.obstacles[i].center.data(), 24);
              a.mutable_data()[4 * i + 3] = t.task.obstacles[i].radius;
            }
            return a;
          })
      .def(pyb::pickle([](const PyReachTask& t) { return pyb::make_tuple(t.k, t.seed); },
                       [](const pyb::tuple& s) {
                         return MakeTask(s[0].cast<long long>(), s[1].cast<long long>());
                       }))
      .def("__repr__", [](const PyReachTask& t) {
        return "<tendril.ReachTask " + std::to_string(t.k) + " of seed " + std::to_string(t.seed) +
               ">";
      });

  m.def(
      "reach_modes",
      []() {
        std::vector<std::string> names;
        for (ReachMode mo : AllReachModes()) names.push_back(ReachModeName(mo));
        return names;
      },
      "The modes `tendril bench --reach` compares, in its order.");
  m.def("reach_task", &MakeTask, pyb::arg("k"), pyb::arg("seed"),
        "Task k (1..N) of seed S, as `tendril bench --reach N --seed S` makes it.");
  m.def(
      "reach_tasks",
      [](long long n, long long seed) {
        if (n < 1 || n > 1000000) throw pyb::value_error("n: must be in 1..1000000");
        std::vector<PyReachTask> out;
        for (long long k = 1; k <= n; ++k) out.push_back(MakeTask(k, seed));
        return out;
      },
      pyb::arg("n"), pyb::arg("seed"), "Tasks 1..n of seed S.");
  m.def(
      "reach_scenario",
      [](const PyReachTask& t, const std::string& mode) {
        Scenario sc = ReachModeScenario(ReachBase(), t.task, ModeNamed(mode));
        sc.name = "reach-" + std::to_string(t.seed) + "-" + std::to_string(t.k);
        return PyScenario{sc};
      },
      pyb::arg("task"), pyb::arg("mode"), "The task's scenario in `mode` (a tendril.Scenario).");
  m.def(
      "run_reach",
      [](const PyReachTask& t, const std::string& mode, pyb::handle params) {
        const ReachMode mo = ModeNamed(mode);
        Scenario sc = ReachModeScenario(ReachBase(), t.task, mo);
        if (!params.is_none()) {
          if (!pyb::isinstance<pyb::dict>(params))
            throw pyb::type_error("params: expected a dict {key: value} of planner parameters");
          for (auto item : pyb::reinterpret_borrow<pyb::dict>(params))
            SetParam(&sc.planner, item.first.cast<std::string>(), item.second);
        }
        ReachRecord r;
        {
          pyb::gil_scoped_release release;
          r = MakeReachRecord(t.k, mo, RunReach(sc));
        }
        return RecordDict(r);
      },
      pyb::arg("task"), pyb::arg("mode"), pyb::arg("params") = pyb::none(),
      "Runs the task in `mode` for 20 s (the GIL released): the record of `tendril bench "
      "--reach --json` as a dict (plan_ms is wall-clock time). params: {key: value} set after "
      "the mode's (a sweep).");
  m.def(
      "reach_record_json", [](pyb::handle record) { return ReachRecordLine(RecordOf(record)); },
      pyb::arg("record"),
      "The record as the JSON line `tendril bench --reach --json` writes (with its newline).");
  m.def(
      "parse_reach_record",
      [](const std::string& line) {
        ReachRecord r;
        std::string error;
        if (!ParseReachRecord(line, &r, &error)) throw pyb::value_error(error);
        return RecordDict(r);
      },
      pyb::arg("line"));
  m.def(
      "reach_table",
      [](pyb::handle records) {
        std::vector<ReachRecord> rs;
        for (pyb::handle r : records) rs.push_back(RecordOf(r));
        return ReachTable(rs);
      },
      pyb::arg("records"), "The table `tendril bench --reach-merge` prints.");
}

}  // namespace tendril::py
