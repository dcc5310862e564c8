#include "core/world/scenario.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "core/base/yaml_reader.h"
#include "core/model/kinematics.h"
#include "core/planner/param_table.h"
#include "core/planner/planner_presets.h"
#include "core/world/scenario_obstacles.h"
#include "core/world/scenario_overrides.h"

namespace tendril {
namespace {

bool FileExists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

Vec3 ToVec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

// The keys of the planner section, or of its map `group` (nullptr: the section itself).
std::vector<std::string> PlannerKeys(const char* group) {
  std::vector<std::string> keys;
  for (const ParamRow& row : PlannerParamTable()) {
    const char* key = group ? (row.group && !std::strcmp(row.group, group) ? row.key : nullptr)
                            : (row.group ? row.group : row.key);
    if (key && std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

// One row of the planner table from map `m` (the planner section or one of its maps).
void ParsePlannerRow(const YamlReader& r, const YAML::Node& m, const ParamRow& row,
                     PlannerParams* p) {
  const YAML::Node v = m[row.key];
  if (!v) return;
  if (row.kind == ParamKind::kChoice) {
    const std::string name = r.String(m, row.key);
    if (!row.SetChoice(name, p)) {
      const std::string allowed = "'" + std::string(row.key) + "' must be " + row.ChoiceList();
      if (row.choice->noun)
        r.Fail(v, "unknown " + std::string(row.choice->noun) + " '" + name + "': " + allowed);
      r.Fail(v, allowed + ", got '" + name + "'");
    }
    return;
  }
  const double x = row.kind == ParamKind::kReal ? r.Number(m, row.key) : r.Integer(m, row.key, 0);
  if (!row.InRange(x)) r.Fail(v, row.RangeMessage() + ", got " + v.Scalar());
  if (row.kind == ParamKind::kReal)
    p->*row.real = x;
  else
    p->*row.integer = static_cast<int>(x);
}

// The planner section (docs/CONVENTIONS.md, Scenario and robot files): every row of the
// planner table, validated against its range, over *p as it is.
void ParsePlannerRows(const YamlReader& r, const YAML::Node& n, PlannerParams* p) {
  std::vector<std::string> keys = PlannerKeys(nullptr);
  keys.push_back("preset");
  r.CheckKeys(n, "planner", keys);
  for (const std::string& group : PlannerKeys(nullptr)) {
    const std::vector<std::string> members = PlannerKeys(group.c_str());
    if (!members.empty() && n[group]) r.CheckKeys(n[group], group, members);
  }
  for (const ParamRow& row : PlannerParamTable()) {
    if (!row.group)
      ParsePlannerRow(r, n, row, p);
    else if (const YAML::Node g = n[row.group])
      ParsePlannerRow(r, g, row, p);
  }
}

// The `preset` key of the planner section `n` (may be null), or `fallback`.
PlannerPreset ParsePreset(const YamlReader& r, const YAML::Node& n, PlannerPreset fallback) {
  if (!n || !n.IsMap() || !n["preset"]) return fallback;
  const std::string name = r.String(n, "preset");
  PlannerPreset preset;
  if (!ParsePlannerPreset(name, &preset)) {
    r.Fail(n["preset"], "'preset' must be arm or paper, got '" + name + "'");
  }
  return preset;
}

// The planner section of a scenario for `robot`: the preset's parameters (the arm preset when
// the file names none; docs/CONVENTIONS.md, Scenario and robot files), the file's rows over
// them, then the global guide's companion settings the file left unset.
PlannerParams ParsePlanner(const YamlReader& r, const YAML::Node& n, const RobotModel& robot,
                           ScenarioText text) {
  const PlannerPreset fallback =
      text == ScenarioText::kRecorded ? PlannerPreset::kPaper : PlannerPreset::kArm;
  PlannerParams p = PresetParams(ParsePreset(r, n, fallback), robot);
  if (n) ParsePlannerRows(r, n, &p);
  if (text == ScenarioText::kFile) {
    GuideCompanions set;
    set.limit_nullspace_below_set = n && n["limit_nullspace_below"];
    set.escape_set = n && n["escape"];
    const std::string conflict = ApplyGuideCompanions(set, &p);
    if (!conflict.empty()) r.Fail(n["guide"], conflict);
  }
  return p;
}

std::string ResolveRobot(const std::string& scenario_file, const std::string& robot) {
  const std::string path = RobotPath(robot);
  if (path == robot && robot.size() && robot[0] != '/') {
    const size_t slash = scenario_file.rfind('/');
    const std::string rel = (slash == std::string::npos ? "" : scenario_file.substr(0, slash + 1));
    if (FileExists(rel + robot)) return rel + robot;
  }
  return path;
}

}  // namespace

Vec3 TargetSpec::At(double t) const {
  const double tm = std::max(0.0, t - start_time);
  if (has_end) {
    const Vec3 d = end - position;
    const double len = d.norm();
    if (len <= 0 || speed <= 0) return position;
    return position + std::min(tm * speed, len) / len * d;
  }
  return position + tm * velocity;
}

TargetSpec TargetSpec::Rebased(double t) const {
  TargetSpec r = *this;
  r.at_tip = false;
  if (t <= start_time) {
    r.start_time = start_time - t;  // not moving yet: the same start position, later
  } else {
    r.position = At(t);  // moving: start from where it is, at once
    r.start_time = 0;
  }
  return r;
}

std::string ScenarioPath(const std::string& name_or_path) {
  const bool is_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
  return is_path ? name_or_path : ConfigDir() + "/scenarios/" + name_or_path + ".yaml";
}

std::vector<std::string> ListScenarios() {
  std::vector<std::string> names;
  const std::string dir = ConfigDir() + "/scenarios";
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      std::string f = e->d_name;
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".yaml") == 0) {
        names.push_back(f.substr(0, f.size() - 5));
      }
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

namespace {

// The stages of ParseScenario, in the file's order. Each reads its section of `root` into *sc.

void ParseRobot(const YamlReader& r, const YAML::Node& root, const std::string& path,
                Scenario* sc) {
  sc->name = r.String(root, "name");
  sc->robot_name = r.String(root, "robot");
  try {
    sc->robot = LoadRobotModel(ResolveRobot(path, sc->robot_name));
  } catch (const ConfigError& e) {
    r.Fail(root["robot"], "robot '" + sc->robot_name + "': " + e.what());
  }
}

void ParseSim(const YamlReader& r, const YAML::Node& s, SimSettings* sim) {
  r.CheckKeys(s, "sim", {"dt", "duration", "seed", "tracker_noise", "estimate", "reach_tolerance"});
  sim->dt = r.Number(s, "dt", sim->dt);
  if (!(sim->dt > 0) || sim->dt > 0.1) r.Fail(s["dt"], "'dt' must be in (0, 0.1] s");
  sim->duration = r.Number(s, "duration", sim->duration);
  if (!(sim->duration > 0)) r.Fail(s["duration"], "'duration' must be > 0");
  const int seed = r.Integer(s, "seed", 1);
  if (seed < 0) r.Fail(s["seed"], "'seed' must be >= 0");
  sim->seed = static_cast<unsigned long long>(seed);
  sim->tracker_noise = r.Number(s, "tracker_noise", 0.0);
  if (sim->tracker_noise < 0) r.Fail(s["tracker_noise"], "'tracker_noise' must be >= 0");
  sim->reach_tolerance = r.Number(s, "reach_tolerance", sim->reach_tolerance);
  if (!(sim->reach_tolerance > 0)) {
    r.Fail(s["reach_tolerance"], "'reach_tolerance' must be > 0 m");
  }
  const std::string estimate = r.String(s, "estimate", "model");
  if (!ParseEstimateMode(estimate, &sim->estimate)) {
    r.Fail(s["estimate"], "'estimate' must be model or observer, not '" + estimate + "'");
  }
}

// The tendon lengths of `initial.tendons`, each within the robot's strain limit.
void ParseTendons(const YamlReader& r, const YAML::Node& t, const RobotModel& robot, VecQ* q) {
  if (!t.IsSequence() || static_cast<int>(t.size()) != robot.num_segments()) {
    r.Fail(t, "'tendons' must list " + std::to_string(robot.num_segments()) +
                  " segments of 3 lengths for robot '" + robot.name + "'");
  }
  for (int s = 0; s < robot.num_segments(); ++s) {
    const auto l = r.Numbers(t[s], "tendons of segment " + std::to_string(s + 1), 3);
    const SegmentSpec& spec = robot.segments[s];
    for (int j = 0; j < 3; ++j) {
      if (l[j] < spec.MinLength() - 1e-12 || l[j] > spec.MaxLength() + 1e-12) {
        std::ostringstream os;
        os << "tendon l" << s + 1 << j + 1 << " = " << l[j] << " m is outside [" << spec.MinLength()
           << ", " << spec.MaxLength() << "] m = (1 +- " << spec.max_strain << ") L";
        r.Fail(t[s][j], os.str());
      }
      (*q)[TendonIndex(s, j)] = l[j];
    }
  }
}

// The initial actuator state: the robot's neutral one unless `initial` says otherwise.
VecQ ParseInitialState(const YamlReader& r, const YAML::Node& root, const RobotModel& robot) {
  VecQ q = robot.NeutralQ();
  if (const YAML::Node init = root["initial"]) {
    r.CheckKeys(init, "initial", {"base", "tendons"});
    if (init["base"]) {
      const auto b = r.Numbers(init["base"], "base", 6);
      for (int i = 0; i < 6; ++i) q[i] = b[i];
    }
    if (const YAML::Node t = init["tendons"]) ParseTendons(r, t, robot, &q);
  }
  return q;
}

// The target's motion; `at_tip` resolves to the tip of the initial state.
TargetSpec ParseTarget(const YamlReader& r, const YAML::Node& root, const RobotModel& robot,
                       const VecQ& initial_q) {
  const YAML::Node tg = root["target"];
  if (!tg) r.Fail(root, "missing required key 'target'");
  r.CheckKeys(tg, "target", {"position", "at_tip", "velocity", "line_to", "speed", "start_time"});
  TargetSpec target;
  target.at_tip = r.Bool(tg, "at_tip", false);
  if (target.at_tip == static_cast<bool>(tg["position"])) {
    r.Fail(tg, "target needs exactly one of 'position' or 'at_tip: true'");
  }
  target.position = target.at_tip ? TipPosition(robot, initial_q) : ToVec3(r.Vec3(tg, "position"));
  target.velocity = ToVec3(r.Vec3(tg, "velocity", {0, 0, 0}));
  target.start_time = r.Number(tg, "start_time", 0.0);
  if (tg["line_to"]) {
    target.has_end = true;
    target.end = ToVec3(r.Vec3(tg, "line_to"));
    if (!tg["speed"]) r.Fail(tg, "'line_to' needs 'speed' [m/s]");
    target.speed = r.PositiveNumber(tg, "speed", 0.0);
    if (tg["velocity"]) r.Fail(tg["velocity"], "give either 'velocity' or 'line_to', not both");
  }
  return target;
}

// The scenario in `root`, parsed from the file (or text) `path` by `r`, read as `text` says.
Scenario ParseScenario(const YAML::Node& root, const std::string& path, ScenarioText text,
                       const YamlReader& r) {
  r.CheckKeys(root, "scenario",
              {"name", "description", "robot", "planner", "sim", "initial", "target", "obstacles",
               "script"});
  Scenario sc;
  ParseRobot(r, root, path, &sc);
  sc.planner = ParsePlanner(r, root["planner"], sc.robot, text);
  if (const YAML::Node s = root["sim"]) ParseSim(r, s, &sc.sim);
  sc.initial_q = ParseInitialState(r, root, sc.robot);
  sc.target = ParseTarget(r, root, sc.robot, sc.initial_q);
  sc.obstacles = ParseObstacles(r, root);
  if (const YAML::Node script = root["script"]) {
    sc.script = ParseActuatorScript(r, script, sc.robot, sc.initial_q);
    if (!sc.obstacles.empty()) {
      r.Fail(script,
             "a script moves the arm without the planner's fields, so a scenario with a "
             "script cannot have obstacles");
    }
  }
  return sc;
}

}  // namespace

const char* EstimateModeName(EstimateMode mode) {
  return mode == EstimateMode::kObserver ? "observer" : "model";
}

bool ParseEstimateMode(const std::string& name, EstimateMode* mode) {
  for (EstimateMode m : {EstimateMode::kModel, EstimateMode::kObserver}) {
    if (name == EstimateModeName(m)) {
      *mode = m;
      return true;
    }
  }
  return false;
}

Scenario LoadScenario(const std::string& name_or_path) { return LoadScenario(name_or_path, {}); }

Scenario LoadScenario(const std::string& name_or_path, const std::vector<std::string>& sets) {
  const std::string path = ScenarioPath(name_or_path);
  if (!FileExists(path)) {
    std::string known;
    for (const auto& n : ListScenarios()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError(path + ": no such scenario file (shipped scenarios: " + known +
                      "; a file of your own is given by its path ending in .yaml)");
  }
  YamlReader r(path);
  const YAML::Node root = YamlReader::LoadFile(path);
  ApplyOverrides(sets, root, &r);
  Scenario sc = ParseScenario(root, path, ScenarioText::kFile, r);
  sc.file = path;
  return sc;
}

Scenario LoadScenarioFromYaml(const std::string& text, const std::string& origin,
                              ScenarioText reading) {
  return ParseScenario(YamlReader::LoadString(text, origin), origin, reading, YamlReader(origin));
}

std::string PlannerParamsToYaml(const PlannerParams& p, ScenarioText text) {
  // Exact: a recording's parameters are the ones the planner ran with, to the last bit. Rows
  // written "unless default" keep the recordings of the paper's scenarios as they were; a map
  // (slowdown) is written whole when any of its rows is. A file's map starts from the paper
  // preset and names the guide's companion limit_nullspace_below, so that reading it as a file
  // gives the same parameters.
  const std::vector<ParamRow>& table = PlannerParamTable();
  const bool file = text == ScenarioText::kFile;
  auto written = [&p, file](const ParamRow& row) {
    const bool companion =
        file && p.guide == GuideMode::kGlobal && row.real == &PlannerParams::limit_nullspace_below;
    return row.write == ParamWrite::kAlways || !row.IsDefault(p) || companion;
  };
  auto same_group = [&table](size_t i, size_t j) {
    return table[i].group && table[j].group && !std::strcmp(table[i].group, table[j].group);
  };
  std::ostringstream os;
  const char* sep = file ? ", " : "";
  os << (file ? "{preset: paper" : "{");
  for (size_t i = 0; i < table.size(); ++i) {
    const ParamRow& row = table[i];
    if (!row.group) {
      if (!written(row)) continue;
      os << sep << row.key << ": " << row.Exact(p);
      sep = ", ";
      continue;
    }
    if (i > 0 && same_group(i - 1, i)) continue;  // written with the group's first row
    size_t end = i;
    bool any = false;
    for (; end < table.size() && same_group(i, end); ++end) any |= written(table[end]);
    if (!any) continue;
    os << sep << row.group << ": {";
    for (size_t j = i; j < end; ++j) {
      os << (j == i ? "" : ", ") << table[j].key << ": " << table[j].Exact(p);
    }
    os << "}";
    sep = ", ";
  }
  os << "}";
  return os.str();
}

PlannerParams PlannerParamsFromYaml(const std::string& text, const std::string& origin) {
  const YAML::Node n = YamlReader::LoadString(text, origin);
  const YamlReader r(origin);
  if (ParsePreset(r, n, PlannerPreset::kPaper) != PlannerPreset::kPaper) {
    r.Fail(n["preset"], "'preset: arm' needs the scenario's robot; give the parameters");
  }
  PlannerParams p;
  ParsePlannerRows(r, n, &p);
  return p;
}

std::string ScenarioToYaml(const Scenario& sc, ScenarioText text) {
  std::ostringstream os;
  os.precision(10);
  auto vec = [&os](const Vec3& v) { os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]"; };
  const PlannerParams& p = sc.planner;
  os << "name: " << sc.name << "\n";
  os << "robot: " << (sc.robot_name.empty() ? sc.robot.name : sc.robot_name) << "\n";
  os << "planner: " << PlannerParamsToYaml(p, text) << "\n";
  os << "sim: {dt: " << sc.sim.dt << ", duration: " << sc.sim.duration << ", seed: " << sc.sim.seed
     << ", tracker_noise: " << sc.sim.tracker_noise;
  // Written only when not the default: the paper's scenarios' recordings stay as they were.
  if (sc.sim.estimate != EstimateMode::kModel) {
    os << ", estimate: " << EstimateModeName(sc.sim.estimate);
  }
  if (sc.sim.reach_tolerance != SimSettings{}.reach_tolerance) {
    os << ", reach_tolerance: " << sc.sim.reach_tolerance;
  }
  os << "}\n";
  os << "initial:\n  base: [";
  for (int i = 0; i < 6; ++i) os << (i ? ", " : "") << sc.initial_q[i];
  os << "]\n  tendons:\n";
  for (int s = 0; s < sc.robot.num_segments(); ++s) {
    os << "    - [" << sc.initial_q[TendonIndex(s, 0)] << ", " << sc.initial_q[TendonIndex(s, 1)]
       << ", " << sc.initial_q[TendonIndex(s, 2)] << "]\n";
  }
  os << "target: {position: ";
  vec(sc.target.position);
  if (sc.target.has_end) {
    os << ", line_to: ";
    vec(sc.target.end);
    os << ", speed: " << sc.target.speed;
  } else {
    os << ", velocity: ";
    vec(sc.target.velocity);
  }
  if (sc.target.start_time > 0) os << ", start_time: " << sc.target.start_time;
  os << "}\n";
  os << "obstacles:" << (sc.obstacles.empty() ? " []" : "") << "\n";
  for (const auto& o : sc.obstacles) {
    os << "  - ";
    WriteObstacle(os, o);
    os << "\n";
  }
  if (!sc.script.empty()) os << ActuatorScriptToYaml(sc.script);  // only scripted scenarios
  return os.str();
}

}  // namespace tendril
