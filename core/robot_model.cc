#include "core/robot_model.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/yaml_reader.h"

namespace tendril {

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

RobotModel LoadRobotModel(const std::string& name_or_path) {
  const std::string path = RobotPath(name_or_path);
  const YAML::Node root = YamlReader::LoadFile(path);
  const YamlReader r(path);
  r.CheckKeys(root, "robot", {"name", "segments", "base", "limits", "drives", "tracker"});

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
          const std::string n = e.as<std::string>();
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
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    r.Fail(root, e.what());
  }
  return m;
}

}  // namespace tendril
