#include "app/interface/state_json.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/planner/tip_feedback.h"
#include "core/world/scenario.h"

namespace tendril::app {
namespace {

using nlohmann::json;

json Vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// A number, or null when not finite (JSON has no NaN or infinity).
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The obstacle nearest the body and the direction toward its nearest surface point from the
// nearest backbone point (unit, world frame), or null when there is none. A sphere's is toward
// its centre from the nearest backbone sample; every other kind's is the exact closest pair's.
json Nearest(const Snapshot& s) {
  int best = -1;
  for (size_t i = 0; i < s.obstacle_clearance.size(); ++i) {
    const double c = s.obstacle_clearance[i];
    if (!std::isfinite(c)) continue;
    if (best < 0 || c < s.obstacle_clearance[best]) best = static_cast<int>(i);
  }
  if (best < 0 || best >= static_cast<int>(s.obstacles.size())) return nullptr;
  // The exact pair's direction where the clearance thread measured one; a sphere's (and a far
  // obstacle's) toward its centre from the nearest backbone sample.
  Vec3 dir = static_cast<size_t>(best) < s.obstacle_direction.size() ? s.obstacle_direction[best]
                                                                     : Vec3::Zero();
  if (dir.squaredNorm() == 0) {
    const Vec3 c = s.obstacles[best].PlanningSphere(s.time_s).center;
    Vec3 from = s.tip;
    double d2 = std::numeric_limits<double>::infinity();
    for (const Vec3& p : s.backbone) {
      if ((p - c).squaredNorm() < d2) {
        d2 = (p - c).squaredNorm();
        from = p;
      }
    }
    if ((c - from).norm() > 0) dir = (c - from).normalized();
  }
  return json{{"obstacle_id", s.obstacles[best].id},
              {"name", ObstacleDisplayName(s.obstacles[best], best)},
              {"distance_m", s.obstacle_clearance[best]},
              {"direction", Vec(dir)}};
}

json FromYaml(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: {
      json a = json::array();
      for (const auto& e : n) a.push_back(FromYaml(e));
      return a;
    }
    case YAML::NodeType::Map: {
      json o = json::object();
      for (const auto& kv : n) o[kv.first.as<std::string>()] = FromYaml(kv.second);
      return o;
    }
    case YAML::NodeType::Scalar: {
      const std::string& t = n.Scalar();
      if (n.Tag() != "!") {  // unquoted: a number or a boolean when it reads as one
        char* end = nullptr;
        const long long i = std::strtoll(t.c_str(), &end, 10);
        if (!t.empty() && end == t.c_str() + t.size()) return i;
        const double v = std::strtod(t.c_str(), &end);
        if (!t.empty() && end == t.c_str() + t.size() && std::isfinite(v)) return v;
        if (t == "true") return true;
        if (t == "false") return false;
      }
      return t;
    }
    default:
      return nullptr;
  }
}

}  // namespace

std::string ObstacleDisplayName(const WorldObstacle& o, int index) {
  if (!o.name.empty()) return o.name;
  const std::string kind = ObstacleKindName(o.kind());
  return o.id >= 0 ? kind + "-" + std::to_string(o.id) : kind + "-i" + std::to_string(index);
}

std::string StateJson(const Snapshot& s, uint64_t seq) {
  json q = json::array();
  for (int i = 0; i < s.q.size(); ++i) q.push_back(s.q[i]);
  json base = json::array();
  for (int i = 0; i < kBaseDof && i < s.q.size(); ++i) base.push_back(s.q[i]);
  json ids = json::array();
  json names = json::array();
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    ids.push_back(s.obstacles[i].id);
    names.push_back(ObstacleDisplayName(s.obstacles[i], static_cast<int>(i)));
  }
  const PspDiagnostics* tip = TipPsp(s.psps.data(), static_cast<int>(s.psps.size()));
  json j = {
      {"v", kInterfaceSchemaVersion},
      {"seq", seq},
      {"snapshot", s.seq},
      {"applied_command", s.applied_command},
      {"t", s.time_s},
      {"cycle", s.cycle},
      {"q", q},
      {"base", base},
      {"tip", Vec(s.tip)},
      {"target", Vec(s.target)},
      {"target_mode", TargetModeName(s.target_motion.mode)},
      {"tip_error_m", s.tip_error},
      {"min_clearance_m", s.obstacles.empty() ? json(nullptr) : Num(s.min_clearance)},
      {"nearest", Nearest(s)},
      {"obstacles", static_cast<int>(s.obstacles.size())},
      {"obstacle_ids", ids},
      {"obstacle_names", names},
      {"w", s.w},
      {"repulsion", Vec(tip != nullptr ? tip->v_rep : Vec3::Zero())},
      {"feedback", Vec(TipFeedback(s.params, s.psps.data(), static_cast<int>(s.psps.size())))},
      {"holding", s.holding},
      {"hold",
       {{"fault", s.holding ? HoldCauseName(s.hold.cause) : ""},
        {"detail", s.holding ? s.hold.detail : ""}}},
      {"paused", s.paused},
      {"guide",
       {{"active", s.guide.active},
        {"planning", s.guide.planning},
        {"following", s.guide.following}}},
      {"local_minimum", s.local_minimum},
      {"plant", s.plant},
  };
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string EventJson(uint64_t seq, double t, const std::string& kind, const std::string& name,
                      const std::string& detail, const std::string& source) {
  json j = {{"v", kInterfaceSchemaVersion},
            {"seq", seq},
            {"t", t},
            {"kind", kind},
            {"name", name},
            {"detail", detail},
            {"source", source}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string WorldJson(const Snapshot& s) {
  if (!s.scenario) return "null";
  const YAML::Node root = YAML::Load(ScenarioToYaml(*s.scenario));
  return FromYaml(root).dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace tendril::app
