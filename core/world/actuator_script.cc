#include "core/world/actuator_script.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/model/tendon_routing.h"

namespace tendril {

void ActuatorScript::At(double t, VecQ* out) const {
  if (empty()) return;
  const double x = std::max(0.0, t) / period;
  const size_t last = q.size() - 1;
  const size_t i = std::min(static_cast<size_t>(x), last);
  if (i >= last) {
    *out = q[last];
    return;
  }
  const double f = x - static_cast<double>(i);
  *out = q[i] + f * (q[i + 1] - q[i]);
}

const std::string& ActuatorScript::LabelAt(double t) const {
  static const std::string kNone;
  if (labels.empty()) return kNone;
  const size_t i = std::min(static_cast<size_t>(std::max(0.0, t) / period), labels.size() - 1);
  return labels[i];
}

ActuatorScript ParseActuatorScript(const YamlReader& r, const YAML::Node& node,
                                   const RobotModel& robot, const VecQ& initial_q) {
  r.CheckKeys(node, "script", {"period", "pulls", "labels"});
  ActuatorScript s;
  s.period = r.PositiveNumber(node, "period", 0.0);
  if (!(s.period >= 1e-3 && s.period <= 10))
    r.Fail(node["period"], "'period' must be in [0.001, 10] s");
  const YAML::Node rows = node["pulls"];
  if (!rows || !rows.IsSequence() || rows.size() < 2) {
    r.Fail(rows ? rows : node, "'pulls' must list at least 2 rows of " +
                                   std::to_string(3 * robot.num_segments()) + " pulls [mm]");
  }
  const int n = 3 * robot.num_segments();
  const std::vector<TendonRoute> routes = RoutingOrDefault(robot);
  for (size_t k = 0; k < rows.size(); ++k) {
    const std::string what = "script row " + std::to_string(k + 1);
    const std::vector<double> mm = r.Numbers(rows[k], what, static_cast<size_t>(n));
    VecQ pulls(n);
    for (int t = 0; t < n; ++t) {
      if (!(std::abs(mm[t]) <= 50)) {
        r.Fail(rows[k][t], what + ": tendon " + std::to_string(t + 1) +
                               "'s pull must be finite and within +-50 mm");
      }
      pulls[t] = mm[t] * 1e-3;
    }
    VecQ q = initial_q;
    if (!LengthsFromPulls(robot, routes, pulls, false, initial_q, &q)) {
      r.Fail(rows[k], what + ": the robot's routing is degenerate");
    }
    for (int seg = 0; seg < robot.num_segments(); ++seg) {
      const SegmentSpec& spec = robot.segments[seg];
      for (int j = 0; j < 3; ++j) {
        const double l = q[TendonIndex(seg, j)];
        if (l < spec.MinLength() - 1e-12 || l > spec.MaxLength() + 1e-12) {
          std::ostringstream os;
          os << what << ": tendon l" << seg + 1 << j + 1 << " would be " << l << " m, outside ["
             << spec.MinLength() << ", " << spec.MaxLength() << "] m = (1 +- " << spec.max_strain
             << ") L";
          r.Fail(rows[k], os.str());
        }
      }
    }
    s.pulls.push_back(pulls);
    s.q.push_back(q);
  }
  s.labels.assign(s.pulls.size(), "");
  if (const YAML::Node labels = node["labels"]) {
    if (!labels.IsSequence()) r.Fail(labels, "'labels' must list [row, name] pairs");
    for (const YAML::Node& l : labels) {
      if (!l.IsSequence() || l.size() != 2) r.Fail(l, "a label is [row, name] (row from 1)");
      const double row = r.AsNumber(l[0], "label row");
      if (!(row >= 1 && row <= static_cast<double>(s.pulls.size())) || row != std::floor(row)) {
        r.Fail(l[0],
               "a label's row must be a whole number in 1.." + std::to_string(s.pulls.size()));
      }
      const std::string name = l[1].as<std::string>("");
      for (size_t k = static_cast<size_t>(row) - 1; k < s.labels.size(); ++k) s.labels[k] = name;
    }
  }
  return s;
}

std::string ActuatorScriptToYaml(const ActuatorScript& s) {
  std::ostringstream os;
  os << "script:\n  period: " << s.period << "\n  labels:";
  std::string last;
  bool any = false;
  std::ostringstream labels;
  for (size_t k = 0; k < s.labels.size(); ++k) {
    if (s.labels[k] == last) continue;
    last = s.labels[k];
    labels << "\n    - [" << k + 1 << ", \"" << last << "\"]";
    any = true;
  }
  os << (any ? labels.str() : " []") << "\n  pulls:\n";
  char buf[32];
  for (const VecQ& p : s.pulls) {
    os << "    - [";
    for (int t = 0; t < p.size(); ++t) {
      std::snprintf(buf, sizeof(buf), "%.6f", p[t] * 1e3);
      os << (t ? ", " : "") << buf;
    }
    os << "]\n";
  }
  return os.str();
}

void FollowScript(const ActuatorScript& script, double t, double dt, const VecQ& q,
                  double speed_cap, VecQ* ref, VecQ* ref_next, VecQ* qdot) {
  constexpr double kCorrection = 0.1;  // [s]: the tracking error is taken out over this time
  script.At(t, ref);
  script.At(t + dt, ref_next);
  *qdot = (*ref_next - *ref) / dt + (*ref - q) / kCorrection;
  for (int i = 0; i < kBaseDof; ++i) (*qdot)[i] = 0;
  for (int i = kBaseDof; i < qdot->size(); ++i) {
    (*qdot)[i] = std::clamp((*qdot)[i], -speed_cap, speed_cap);
  }
}

}  // namespace tendril
