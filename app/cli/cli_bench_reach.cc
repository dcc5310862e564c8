// `tendril bench --reach N [--seed S] [--shard I/K | --task K] [--mode M] [--json FILE]
// [--save-scenario FILE]` and `--reach-merge FILES...` (docs/CONVENTIONS.md, Global guide: reach
// benchmark). Task k (1..N) of seed S is GenerateReachTask's task S * 1000000 + k from
// wholebody-demo's start; shard I/K runs the tasks with k % K == I - 1, --task K only task K.
// Each task runs in every mode (or --mode's) for 20 s; one JSON line per task and mode.
#include "app/cli/cli_bench_reach.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "core/base/config_error.h"
#include "core/base/exit_codes.h"
#include "core/base/json_writer.h"
#include "core/loop/reach_run.h"

namespace tendril::app {
namespace {

// One line of the per-task JSON.
struct ReachRecord {
  long long task = 0;
  std::string mode;
  bool reached = false, contact = false;
  double final_error_mm = 0;
  double time_to_reach_s = -1;
  std::vector<double> plan_ms;
};

bool ParseShard(const std::string& text, int* index, int* count, std::string* error) {
  const size_t slash = text.find('/');
  char* end = nullptr;
  if (slash != std::string::npos) {
    const long i = std::strtol(text.c_str(), &end, 10);
    if (end == text.c_str() + slash) {
      const long k = std::strtol(text.c_str() + slash + 1, &end, 10);
      if (*end == '\0' && slash + 1 < text.size() && k >= 1 && i >= 1 && i <= k) {
        *index = static_cast<int>(i);
        *count = static_cast<int>(k);
        return true;
      }
    }
  }
  *error = "--shard must be I/K with 1 <= I <= K (e.g. 1/4), got '" + text + "'";
  return false;
}

void WriteRecord(std::ostream& os, const ReachRecord& r) {
  JsonWriter w(os, false);
  w.BeginObject();
  w.Field("task", r.task);
  w.Field("mode", r.mode);
  w.Field("reached", r.reached);
  w.Field("contact", r.contact);
  w.Field("final_error_mm", r.final_error_mm);
  w.Field("time_to_reach_s", r.time_to_reach_s);
  w.Key("plan_ms").BeginArray();
  for (double v : r.plan_ms) w.Value(v);
  w.EndArray();
  w.EndObject();
  os << "\n";
}

// The value text after "key": in a line written by WriteRecord.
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

bool ParseRecord(const std::string& line, ReachRecord* r, std::string* error) {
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
  if (!num("final_error_mm", &r->final_error_mm) || !num("time_to_reach_s", &r->time_to_reach_s))
    return false;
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

void PrintTable(const std::vector<ReachRecord>& records) {
  std::map<std::string, std::vector<const ReachRecord*>> by_mode;
  for (const ReachRecord& r : records) by_mode[r.mode].push_back(&r);
  std::printf(
      "| mode | reached (<= 5 mm, no contact) | runs with a contact | median final error "
      "| median time to reach | median plan (p95) |\n|---|---|---|---|---|---|\n");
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
    std::printf("| %s | %d / %zu | %d | %s | %s | %s |\n", ReachModeName(m), reached,
                it->second.size(), contact, Cell("%.1f mm", Median(err)).c_str(),
                Cell("%.1f s", Median(ttr)).c_str(), plans.c_str());
  }
}

int Merge(const ReachBenchOptions& opt) {
  std::vector<ReachRecord> records;
  for (const std::string& file : opt.merge) {
    std::ifstream in(file);
    if (!in) {
      std::cerr << "tendril bench: cannot read '" << file << "'\n";
      return kExitUsage;
    }
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.empty()) continue;
      ReachRecord r;
      std::string error;
      if (!ParseRecord(line, &r, &error)) {
        std::cerr << "tendril bench: " << file << ":" << n << ": " << error << "\n";
        return kExitUsage;
      }
      records.push_back(std::move(r));
    }
  }
  std::printf("%zu task runs from %zu files\n", records.size(), opt.merge.size());
  PrintTable(records);
  return kExitOk;
}

Scenario ModeScenario(const Scenario& base, const ReachTask& task, ReachMode mode) {
  Scenario sc = ReachTaskScenario(base, task);
  SetReachMode(mode, &sc.planner);
  return sc;
}

ReachRecord RunOne(const Scenario& base, const ReachTask& task, long long k, ReachMode mode,
                   bool verbose) {
  const ReachOutcome o = RunReach(ModeScenario(base, task, mode));
  if (verbose) {  // --task: what a single run needs to be understood
    std::fprintf(stderr,
                 "task %lld %s: %s, final error %.2f mm, min clearance %.2f mm, plans %d "
                 "(replans %d, failures %d)%s%s\n",
                 k, ReachModeName(mode), o.reached ? "reached" : "missed", o.final_error * 1e3,
                 o.min_clearance * 1e3, o.plans, o.replans, o.failures,
                 o.guide_message.empty() ? "" : ", last: ", o.guide_message.c_str());
  }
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

// The modes to run: all, or --mode's (false: *error says why).
bool SelectModes(const std::string& name, std::vector<ReachMode>* modes, std::string* error) {
  std::string names;
  for (ReachMode m : AllReachModes()) {
    if (name.empty() || name == ReachModeName(m)) modes->push_back(m);
    names += std::string(names.empty() ? "" : ", ") + ReachModeName(m);
  }
  if (!modes->empty()) return true;
  *error = "--mode must be one of " + names + ", got '" + name + "'";
  return false;
}

// --task and --save-scenario against N and --shard (false: *error says why).
bool CheckTaskOptions(const ReachBenchOptions& opt, std::string* error) {
  if (opt.task != 0 && (opt.task < 1 || opt.task > opt.tasks)) {
    *error =
        "--task must be in 1.." + std::to_string(opt.tasks) + ", got " + std::to_string(opt.task);
    return false;
  }
  if (opt.task != 0 && !opt.shard.empty()) {
    *error = "--task and --shard exclude each other";
    return false;
  }
  if (!opt.save_scenario.empty() && opt.task == 0) {
    *error = "--save-scenario needs --task K";
    return false;
  }
  return true;
}

// --save-scenario: task K's scenario in the first selected mode, for `tendril run --scenario`.
bool SaveTaskScenario(const ReachBenchOptions& opt, Scenario sc) {
  sc.name = "reach-" + std::to_string(opt.seed) + "-" + std::to_string(opt.task);
  std::ofstream out(opt.save_scenario);
  out << "# tendril bench --reach N --seed " << opt.seed << " --task " << opt.task << "\n"
      << ScenarioToYaml(sc);
  if (out) return true;
  std::cerr << "tendril bench: cannot write '" << opt.save_scenario << "'\n";
  return false;
}

}  // namespace

int ReachBench(const ReachBenchOptions& opt) {
  if (!opt.merge.empty()) return Merge(opt);
  if (opt.tasks < 1 || opt.tasks > 1000000) {
    std::cerr << "tendril bench: --reach must be in 1..1000000, got " << opt.tasks << "\n";
    return kExitUsage;
  }
  if (opt.seed < 0) {
    std::cerr << "tendril bench: --seed must be >= 0, got " << opt.seed << "\n";
    return kExitUsage;
  }
  int shard = 1, shards = 1;
  std::string error;
  std::vector<ReachMode> modes;
  if ((!opt.shard.empty() && !ParseShard(opt.shard, &shard, &shards, &error)) ||
      !SelectModes(opt.mode, &modes, &error) || !CheckTaskOptions(opt, &error)) {
    std::cerr << "tendril bench: " << error << "\n";
    return kExitUsage;
  }
  std::ofstream file;
  const bool lines_to_stdout = opt.json_file == "-";
  if (!opt.json_file.empty() && !lines_to_stdout) {
    file.open(opt.json_file);
    if (!file) {
      std::cerr << "tendril bench: cannot write '" << opt.json_file << "'\n";
      return kExitUsage;
    }
  }
  const Scenario base = ReachBaseScenario();
  std::vector<ReachRecord> records;
  long long done = 0, mine = 0;
  auto selected = [&](long long k) {
    return opt.task != 0 ? k == opt.task : k % shards == shard - 1;
  };
  for (long long k = 1; k <= opt.tasks; ++k) mine += selected(k);
  for (long long k = 1; k <= opt.tasks; ++k) {
    if (!selected(k)) continue;
    const std::uint64_t seed = static_cast<std::uint64_t>(opt.seed) * 1000000ULL + k;
    const ReachTask task = GenerateReachTask(base.robot, base.planner, base.initial_q, seed);
    if (!opt.save_scenario.empty() &&
        !SaveTaskScenario(opt, ModeScenario(base, task, modes.front())))
      return kExitUsage;
    for (ReachMode m : modes) {
      records.push_back(RunOne(base, task, k, m, opt.task != 0));
      if (file.is_open()) WriteRecord(file, records.back());
      if (lines_to_stdout) WriteRecord(std::cout, records.back());
      file.flush();
    }
    ++done;
    std::fprintf(stderr, "task %lld (%lld/%lld of shard %d/%d)\n", k, done, mine, shard, shards);
  }
  if (!lines_to_stdout) {
    std::printf("reach benchmark: %lld tasks, seed %lld, shard %d/%d, 20 s each, mu 0.25\n", done,
                opt.seed, shard, shards);
    PrintTable(records);
  }
  return kExitOk;
}

}  // namespace tendril::app
