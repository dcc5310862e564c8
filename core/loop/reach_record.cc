#include "core/loop/reach_record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "core/base/json_writer.h"

namespace tendril {

ReachRecord MakeReachRecord(long long k, ReachMode mode, const ReachOutcome& o) {
  ReachRecord r;
  r.task = k;
  r.mode = ReachModeName(mode);
  r.reached = o.reached;
  r.contact = o.contact;
  r.final_error_mm = o.final_error * 1e3;
  r.time_to_reach_s = o.time_to_reach;
  r.plan_ms = o.plan_ms;
  return r;
}

Scenario ReachModeScenario(const Scenario& base, const ReachTask& task, ReachMode mode) {
  Scenario sc = ReachTaskScenario(base, task);
  SetReachMode(mode, &sc.planner);
  return sc;
}

ReachTask ReachTaskOfSeed(const Scenario& base, long long seed, long long k) {
  const std::uint64_t s = static_cast<std::uint64_t>(seed) * 1000000ULL + k;
  return GenerateReachTask(base.robot, base.planner, base.initial_q, s);
}

std::string ReachRecordLine(const ReachRecord& r) {
  std::ostringstream os;
  WriteReachRecord(os, r);
  return os.str();
}

void WriteReachRecord(std::ostream& os, const ReachRecord& r) {
  JsonWriter w(os, false);
  w.BeginObject();
  w.Field("task", r.task);
  w.Field("mode", r.mode);
  w.Field("reached", r.reached);
  w.Field("contact", r.contact);
  w.Field("final_error_mm", r.final_error_mm);
  w.Key("time_to_reach_s");  // null: never within the tolerance
  r.time_to_reach_s >= 0 ? w.Value(r.time_to_reach_s) : w.Null();
  w.Key("plan_ms").BeginArray();
  for (double v : r.plan_ms) w.Value(v);
  w.EndArray();
  w.EndObject();
  os << "\n";
}

namespace {

// The value text after "key": in a line written by WriteReachRecord.
bool FieldText(const std::string& line, const std::string& key, std::string* text) {
  const std::string k = "\"" + key + "\":";
  size_t p = line.find(k);
  if (p == std::string::npos) return false;
  p += k.size();
  while (p < line.size() && line[p] == ' ') ++p;
  size_t e = p;
  if (p < line.size() && line[p] == '[') {
    e = line.find(']', p);
    if (e == std::string::npos) return false;
    *text = line.substr(p + 1, e - p - 1);
    return true;
  }
  if (p < line.size() && line[p] == '"') {
    e = line.find('"', p + 1);
    if (e == std::string::npos) return false;
    *text = line.substr(p + 1, e - p - 1);
    return true;
  }
  while (e < line.size() && line[e] != ',' && line[e] != '}') ++e;
  *text = line.substr(p, e - p);
  return true;
}

bool ParseNumber(const std::string& text, double* v) {
  if (text == "null") {
    *v = NAN;
    return true;
  }
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

}  // namespace

bool ParseReachRecord(const std::string& line, ReachRecord* r, std::string* error) {
  std::string t;
  double v = 0;
  auto num = [&](const char* key, double* out) {
    if (!FieldText(line, key, &t) || !ParseNumber(t, out)) {
      *error = std::string("missing or bad \"") + key + "\"";
      return false;
    }
    return true;
  };
  auto flag = [&](const char* key, bool* out) {
    if (!FieldText(line, key, &t) || (t != "true" && t != "false")) {
      *error = std::string("missing or bad \"") + key + "\"";
      return false;
    }
    *out = t == "true";
    return true;
  };
  if (!num("task", &v)) return false;
  r->task = static_cast<long long>(v);
  if (!FieldText(line, "mode", &r->mode) || r->mode.empty()) {
    *error = "missing \"mode\"";
    return false;
  }
  if (!flag("reached", &r->reached) || !flag("contact", &r->contact)) return false;
  if (!num("final_error_mm", &r->final_error_mm)) return false;
  // null (or the -1 of older files): the task was never within the tolerance.
  if (FieldText(line, "time_to_reach_s", &t) && t == "null") {
    r->time_to_reach_s = -1;
  } else if (!num("time_to_reach_s", &r->time_to_reach_s)) {
    return false;
  }
  if (!FieldText(line, "plan_ms", &t)) {
    *error = "missing \"plan_ms\"";
    return false;
  }
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!ParseNumber(item, &v)) {
      *error = "bad \"plan_ms\" entry '" + item + "'";
      return false;
    }
    r->plan_ms.push_back(v);
  }
  return true;
}

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * v.size())) - 1);
  return v[i];
}

std::string Cell(const char* fmt, double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

std::string ReachTable(const std::vector<ReachRecord>& records) {
  std::map<std::string, std::vector<const ReachRecord*>> by_mode;
  for (const ReachRecord& r : records) by_mode[r.mode].push_back(&r);
  std::string out =
      "| mode | reached (<= 5 mm, no contact) | runs with a contact | median final error "
      "| median time to reach | median plan (p95) |\n|---|---|---|---|---|---|\n";
  for (ReachMode m : AllReachModes()) {
    const auto it = by_mode.find(ReachModeName(m));
    if (it == by_mode.end()) continue;
    int reached = 0, contact = 0;
    std::vector<double> err, ttr, plan;
    for (const ReachRecord* r : it->second) {
      reached += r->reached;
      contact += r->contact;
      err.push_back(r->final_error_mm);
      if (r->reached && r->time_to_reach_s >= 0) ttr.push_back(r->time_to_reach_s);
      plan.insert(plan.end(), r->plan_ms.begin(), r->plan_ms.end());
    }
    const std::string plans = plan.empty() ? "-"
                                           : Cell("%.1f ms", Median(plan)) + " (" +
                                                 Cell("%.0f ms", Percentile(plan, 0.95)) + ")";
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %d / %zu | %d | %s | %s | %s |\n", ReachModeName(m),
                  reached, it->second.size(), contact, Cell("%.1f mm", Median(err)).c_str(),
                  Cell("%.1f s", Median(ttr)).c_str(), plans.c_str());
    out += row;
  }
  return out;
}

}  // namespace tendril
