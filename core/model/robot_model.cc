#include "core/model/robot_model.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "core/base/yaml_reader.h"

namespace tendril {
namespace {

void ParseDrives(const YamlReader& r, const YAML::Node& n, DriveConfig* d) {
  r.CheckKeys(n, "drives",
              {"gear_ratio", "pulley_radius", "counts_per_turn", "node_ids", "baud", "max_accel",
               "reply_timeout", "stale_limit", "max_missed"});
  d->gear_ratio = r.PositiveNumber(n, "gear_ratio", d->gear_ratio);
  d->pulley_radius = r.PositiveNumber(n, "pulley_radius", d->pulley_radius);
  d->counts_per_turn = r.Integer(n, "counts_per_turn", d->counts_per_turn);
  if (d->counts_per_turn <= 0) r.Fail(n["counts_per_turn"], "'counts_per_turn' must be > 0");
  if (n["node_ids"]) {
    const auto ids = r.Numbers(n["node_ids"], "node_ids", 3);
    for (int j = 0; j < 3; ++j) {
      if (ids[j] != static_cast<int>(ids[j]) || ids[j] < 1 || ids[j] > 127) {
        r.Fail(n["node_ids"], "'node_ids' must be 3 integers in 1..127");
      }
      d->node_ids[j] = static_cast<int>(ids[j]);
    }
    if (d->node_ids[0] == d->node_ids[1] || d->node_ids[0] == d->node_ids[2] ||
        d->node_ids[1] == d->node_ids[2]) {
      r.Fail(n["node_ids"], "'node_ids' must be distinct");
    }
  }
  d->baud = r.Integer(n, "baud", d->baud);
  d->max_accel = r.PositiveNumber(n, "max_accel", d->max_accel);
  d->reply_timeout = r.PositiveNumber(n, "reply_timeout", d->reply_timeout);
  // The fault table allows 100 ms from the last good reply to zero velocity; the quick stop
  // itself takes up to 10 ms after the decision (docs/DEVICES.md, Timing).
  d->stale_limit = r.PositiveNumber(n, "stale_limit", d->stale_limit);
  if (d->stale_limit > 0.09) {
    r.Fail(n["stale_limit"], "'stale_limit' must be at most 0.09 s (HOLD within 100 ms)");
  }
  if (d->stale_limit < d->reply_timeout) {
    r.Fail(n["stale_limit"] ? n["stale_limit"] : n["reply_timeout"],
           "'stale_limit' must be at least 'reply_timeout'");
  }
  d->max_missed = r.Integer(n, "max_missed", d->max_missed);
  if (d->max_missed < 1 || d->max_missed > 20) {
    r.Fail(n["max_missed"], "'max_missed' must be an integer in 1..20");
  }
}

double NonNegative(const YamlReader& r, const YAML::Node& n, const std::string& key,
                   double fallback);

void ParseTracker(const YamlReader& r, const YAML::Node& n, TrackerConfig* t) {
  r.CheckKeys(n, "tracker",
              {"baud", "to_base", "tip_tool", "obstacle_tool", "obstacle_radius", "max_frame_age",
               "max_rms_mm", "max_jump", "tip_marker_offset"});
  t->baud = r.Integer(n, "baud", t->baud);
  if (const YAML::Node tb = n["to_base"]) {
    // Tracker frame -> robot world frame: p_world = R * p_tracker + translation.
    r.CheckKeys(tb, "to_base", {"translation", "rpy"});
    const auto p = r.Vec3(tb, "translation", {0, 0, 0});
    const auto a = r.Vec3(tb, "rpy", {0, 0, 0});
    t->tracker_to_base.setIdentity();
    t->tracker_to_base.linear() =
        (Eigen::AngleAxisd(a[2], Vec3::UnitZ()) * Eigen::AngleAxisd(a[1], Vec3::UnitY()) *
         Eigen::AngleAxisd(a[0], Vec3::UnitX()))
            .toRotationMatrix();
    t->tracker_to_base.translation() = Vec3(p[0], p[1], p[2]);
  }
  t->tip_tool = r.Integer(n, "tip_tool", t->tip_tool);
  t->obstacle_tool = r.Integer(n, "obstacle_tool", t->obstacle_tool);
  if (t->tip_tool < 0 || t->tip_tool >= 8 || t->obstacle_tool < -1 || t->obstacle_tool >= 8 ||
      t->tip_tool == t->obstacle_tool) {
    r.Fail(n, "'tip_tool' must be in 0..7 and 'obstacle_tool' in -1..7, different from it");
  }
  t->obstacle_radius = r.PositiveNumber(n, "obstacle_radius", t->obstacle_radius);
  t->max_frame_age = r.PositiveNumber(n, "max_frame_age", t->max_frame_age);
  t->max_rms_mm = r.PositiveNumber(n, "max_rms_mm", t->max_rms_mm);
  t->max_jump = r.PositiveNumber(n, "max_jump", t->max_jump);
  t->tip_marker_offset = r.Number(n, "tip_marker_offset", t->tip_marker_offset);
  if (std::abs(t->tip_marker_offset) > 0.1) {
    r.Fail(n["tip_marker_offset"], "'tip_marker_offset' must be within +-0.1 m");
  }
}

// `routing`: one entry per tendon in tendon order (segment 1's three, then segment 2's, ...), each
// with the tendon's angle [rad] and distance [m] in every segment it passes through (docs/
// CALIBRATION.md, The model).
void ParseRouting(const YamlReader& r, const YAML::Node& n, int num_segments,
                  std::vector<TendonRoute>* routes) {
  if (!n.IsSequence() || n.size() != static_cast<size_t>(3 * num_segments)) {
    r.Fail(n, "'routing' must list " + std::to_string(3 * num_segments) +
                  " tendons (3 per segment, segment 1 first)");
  }
  routes->clear();
  for (size_t t = 0; t < n.size(); ++t) {
    const YAML::Node e = n[t];
    r.CheckKeys(e, "routing entry", {"angle", "distance", "zero_offset", "slack"});
    const size_t passes = t / 3 + 1;
    if (!e["angle"] || !e["distance"]) {
      r.Fail(e, "routing: tendon " + std::to_string(t + 1) + " needs 'angle' and 'distance' (" +
                    std::to_string(passes) + " each, one per segment it passes)");
    }
    const auto a = r.Numbers(e["angle"], "angle", passes);
    const auto d = r.Numbers(e["distance"], "distance", passes);
    TendonRoute route;
    for (size_t k = 0; k < passes; ++k) {
      if (!(d[k] > 0 && d[k] < 1)) r.Fail(e["distance"], "routing: 'distance' must be in (0, 1) m");
      route.angle[k] = a[k];
      route.distance[k] = d[k];
    }
    route.zero_offset = r.Number(e, "zero_offset", 0.0);
    if (std::abs(route.zero_offset) > 0.05) {
      r.Fail(e["zero_offset"], "routing: 'zero_offset' must be within +-0.05 m");
    }
    route.slack = NonNegative(r, e, "slack", 0.0);
    if (route.slack > 0.01) r.Fail(e["slack"], "routing: 'slack' is at most 0.01 m");
    routes->push_back(route);
  }
}

double NonNegative(const YamlReader& r, const YAML::Node& n, const std::string& key,
                   double fallback) {
  const double v = r.Number(n, key, fallback);
  if (v < 0) r.Fail(n[key], "'" + key + "' must be >= 0, got " + n[key].Scalar());
  return v;
}

void ParsePlantModel(const YamlReader& r, const YAML::Node& n, int num_segments,
                     PlantModelConfig* p) {
  r.CheckKeys(n, "plant_model",
              {"tendon_stiffness", "pretension", "slack", "backlash", "bending_stiffness",
               "mass_per_length", "gravity", "tracker_axis_noise", "routing"});
  if (const YAML::Node routing = n["routing"]) {
    ParseRouting(r, routing, num_segments, &p->routing);
  }
  p->tendon_stiffness = NonNegative(r, n, "tendon_stiffness", p->tendon_stiffness);
  p->pretension = NonNegative(r, n, "pretension", p->pretension);
  if (p->pretension > 0 && p->tendon_stiffness == 0) {
    r.Fail(n["pretension"], "'pretension' needs 'tendon_stiffness' (EA) > 0");
  }
  p->slack = NonNegative(r, n, "slack", p->slack);
  p->backlash = NonNegative(r, n, "backlash", p->backlash);
  if (p->slack > 0.01 || p->backlash > 0.01) {
    r.Fail(n, "plant_model: 'slack' and 'backlash' are at most 0.01 m");
  }
  p->bending_stiffness = NonNegative(r, n, "bending_stiffness", p->bending_stiffness);
  p->mass_per_length = NonNegative(r, n, "mass_per_length", p->mass_per_length);
  if ((p->bending_stiffness > 0) != (p->mass_per_length > 0)) {
    r.Fail(n, "plant_model: gravity sag needs both 'bending_stiffness' and 'mass_per_length'");
  }
  const auto g = r.Vec3(n, "gravity", {p->gravity[0], p->gravity[1], p->gravity[2]});
  p->gravity = Vec3(g[0], g[1], g[2]);
  p->tracker_axis_noise = NonNegative(r, n, "tracker_axis_noise", p->tracker_axis_noise);
}

void ParseEstimation(const YamlReader& r, const YAML::Node& n, EstimationConfig* e) {
  r.CheckKeys(n, "estimation",
              {"homing_tolerance", "homing_axis_tolerance", "homing_prior_sigma", "tracker_sigma",
               "axis_sigma", "offset_sigma", "offset_walk", "offset_per_motion", "max_offset",
               "mismatch_tolerance", "mismatch_time"});
  e->homing_tolerance = r.PositiveNumber(n, "homing_tolerance", e->homing_tolerance);
  e->homing_axis_tolerance = r.PositiveNumber(n, "homing_axis_tolerance", e->homing_axis_tolerance);
  e->homing_prior_sigma = r.PositiveNumber(n, "homing_prior_sigma", e->homing_prior_sigma);
  e->tracker_sigma = r.PositiveNumber(n, "tracker_sigma", e->tracker_sigma);
  e->axis_sigma = r.PositiveNumber(n, "axis_sigma", e->axis_sigma);
  e->offset_sigma = r.PositiveNumber(n, "offset_sigma", e->offset_sigma);
  e->offset_walk = NonNegative(r, n, "offset_walk", e->offset_walk);
  e->offset_per_motion = NonNegative(r, n, "offset_per_motion", e->offset_per_motion);
  e->max_offset = r.PositiveNumber(n, "max_offset", e->max_offset);
  e->mismatch_tolerance = r.PositiveNumber(n, "mismatch_tolerance", e->mismatch_tolerance);
  e->mismatch_time = r.PositiveNumber(n, "mismatch_time", e->mismatch_time);
}

bool IsBaud(int b) {
  return b == 9600 || b == 19200 || b == 38400 || b == 57600 || b == 115200 || b == 230400 ||
         b == 921600;
}

}  // namespace

double RobotModel::NominalLength() const {
  double sum = 0;
  for (const auto& s : segments) sum += s.normal_length;
  return sum;
}

VecQ RobotModel::NeutralQ() const {
  VecQ q(dof());
  for (int i = 0; i < kBaseDof; ++i) q[i] = base_pose[i];
  for (int i = 0; i < num_segments(); ++i) {
    for (int j = 0; j < 3; ++j) q[TendonIndex(i, j)] = segments[i].normal_length;
  }
  return q;
}

void RobotModel::Validate() const {
  if (segments.empty()) throw std::invalid_argument("robot has no segments");
  if (num_segments() > kMaxSegments) {
    throw std::invalid_argument("robot has " + std::to_string(num_segments()) +
                                " segments; at most " + std::to_string(kMaxSegments));
  }
  for (size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    const std::string where = "segment " + std::to_string(i + 1) + ": ";
    if (!(s.tendon_radius > 0)) throw std::invalid_argument(where + "tendon_radius must be > 0");
    if (!(s.normal_length > 0)) throw std::invalid_argument(where + "length must be > 0");
    if (!(s.max_strain > 0 && s.max_strain < 1)) {
      throw std::invalid_argument(where + "max_strain must be in (0, 1)");
    }
    if (!std::isfinite(s.tendon_offset)) {
      throw std::invalid_argument(where + "tendon_offset must be finite");
    }
    if (!(s.body_radius >= 0)) throw std::invalid_argument(where + "body_radius must be >= 0");
  }
  for (const auto* routes : {&routing, &plant_model.routing}) {
    if (!routes->empty() && routes->size() != static_cast<size_t>(3 * num_segments())) {
      throw std::invalid_argument("routing must have 3 tendons per segment");
    }
  }
  if (!(limits.tendon_speed > 0 && limits.base_linear_speed > 0 && limits.base_angular_speed > 0)) {
    throw std::invalid_argument("limits must be > 0");
  }
}

std::string ConfigDir() {
  if (const char* env = std::getenv("TENDRIL_CONFIG_DIR")) return env;
  return std::string(TENDRIL_SOURCE_DIR) + "/config";
}

std::string RobotPath(const std::string& name_or_path) {
  const bool is_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
  return is_path ? name_or_path : ConfigDir() + "/robots/" + name_or_path + ".yaml";
}

namespace {

// A robot name that names no shipped robot: where it looked, what is shipped, and how to give a
// file of one's own (docs/KEYS.md, Names and paths).
[[noreturn]] void FailNoRobot(const std::string& name, const std::string& path) {
  std::vector<std::string> names;
  const std::string dir = ConfigDir() + "/robots";
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string f = e->d_name;
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".yaml") == 0)
        names.push_back(f.substr(0, f.size() - 5));
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ConfigError("no robot named '" + name + "' (looked for " + path +
                    "; shipped robots: " + list + "); a robot file of your own is given by its " +
                    "path ending in .yaml, e.g. '" + name + ".yaml' (a scenario's relative path " +
                    "is tried next to the scenario first)");
}

}  // namespace

RobotModel LoadRobotModel(const std::string& name_or_path) {
  const std::string path = RobotPath(name_or_path);
  const std::string shipped = ConfigDir() + "/robots/";
  struct stat st;
  if (path.rfind(shipped, 0) == 0 && path.size() > shipped.size() + 5 &&
      stat(path.c_str(), &st) != 0) {
    FailNoRobot(path.substr(shipped.size(), path.size() - shipped.size() - 5), path);
  }
  const YAML::Node root = YamlReader::LoadFile(path);
  const YamlReader r(path);
  r.CheckKeys(root, "robot",
              {"name", "segments", "base", "limits", "drives", "tracker", "plant_model",
               "estimation", "routing", "calibration"});

  RobotModel m;
  m.name = r.String(root, "name");
  const YAML::Node segs = root["segments"];
  if (!segs) r.Fail(root, "missing required key 'segments'");
  if (!segs.IsSequence() || segs.size() == 0) r.Fail(segs, "'segments' must be a non-empty list");
  if (segs.size() > static_cast<size_t>(kMaxSegments)) {
    r.Fail(segs, "at most " + std::to_string(kMaxSegments) + " segments are supported");
  }
  for (const auto& s : segs) {
    r.CheckKeys(s, "segment",
                {"tendon_radius", "length", "max_strain", "tendon_offset", "body_radius"});
    SegmentSpec spec;
    spec.tendon_radius = r.PositiveNumber(s, "tendon_radius", spec.tendon_radius);
    spec.normal_length = r.PositiveNumber(s, "length", spec.normal_length);
    spec.max_strain = r.PositiveNumber(s, "max_strain", spec.max_strain);
    if (spec.max_strain >= 1) r.Fail(s["max_strain"], "'max_strain' must be < 1");
    spec.tendon_offset = r.Number(s, "tendon_offset", 0.0);
    spec.body_radius = r.Number(s, "body_radius", spec.tendon_radius);
    if (spec.body_radius < 0) r.Fail(s["body_radius"], "'body_radius' must be >= 0");
    m.segments.push_back(spec);
  }
  if (const YAML::Node base = root["base"]) {
    r.CheckKeys(base, "base", {"pose", "locked"});
    if (base["pose"]) {
      const auto p = r.Numbers(base["pose"], "pose", 6);
      for (int i = 0; i < 6; ++i) m.base_pose[i] = p[i];
    }
    if (const YAML::Node locked = base["locked"]) {
      if (locked.IsScalar() && (locked.Scalar() == "all" || locked.Scalar() == "true")) {
        m.base_locked.fill(true);
      } else if (locked.IsSequence()) {
        for (const auto& e : locked) {
          if (!e.IsScalar())
            r.Fail(e, "'locked' entries must be names (x, y, z, roll, pitch, yaw)");
          const std::string n = e.Scalar();
          bool found = false;
          for (int i = 0; i < 6; ++i) {
            if (n == kBaseDofNames[i]) m.base_locked[i] = found = true;
          }
          if (!found) r.Fail(e, "unknown base DOF '" + n + "' (x, y, z, roll, pitch, yaw)");
        }
      } else {
        r.Fail(locked, "'locked' must be 'all' or a list of x, y, z, roll, pitch, yaw");
      }
    }
  }
  if (const YAML::Node lim = root["limits"]) {
    r.CheckKeys(lim, "limits", {"tendon_speed", "base_linear_speed", "base_angular_speed"});
    m.limits.tendon_speed = r.PositiveNumber(lim, "tendon_speed", m.limits.tendon_speed);
    m.limits.base_linear_speed =
        r.PositiveNumber(lim, "base_linear_speed", m.limits.base_linear_speed);
    m.limits.base_angular_speed =
        r.PositiveNumber(lim, "base_angular_speed", m.limits.base_angular_speed);
  }
  if (const YAML::Node d = root["drives"]) {
    ParseDrives(r, d, &m.drives);
    if (!IsBaud(m.drives.baud))
      r.Fail(d, "drives: unsupported 'baud' " + std::to_string(m.drives.baud));
  }
  if (const YAML::Node t = root["tracker"]) {
    ParseTracker(r, t, &m.tracker);
    if (!IsBaud(m.tracker.baud))
      r.Fail(t, "tracker: unsupported 'baud' " + std::to_string(m.tracker.baud));
  }
  if (const YAML::Node p = root["plant_model"]) {
    ParsePlantModel(r, p, m.num_segments(), &m.plant_model);
  }
  if (const YAML::Node routing = root["routing"]) {
    ParseRouting(r, routing, m.num_segments(), &m.routing);
  }
  // `calibration` is the record `tendril calibrate` writes (data, date, figures); it does not
  // change the model (docs/CALIBRATION.md, The written robot file).
  if (const YAML::Node cal = root["calibration"]) {
    if (!cal.IsMap()) r.Fail(cal, "'calibration' must be a map");
  }
  if (const YAML::Node e = root["estimation"]) ParseEstimation(r, e, &m.estimation);
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    r.Fail(root, e.what());
  }
  return m;
}

}  // namespace tendril
