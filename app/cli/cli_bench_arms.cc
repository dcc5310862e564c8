#include "app/cli/cli_bench_arms.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <vector>

#include "core/base/exit_codes.h"
#include "core/base/json_writer.h"
#include "core/loop/arm_reach.h"

namespace tendril::app {
namespace {

struct SizeRow {
  int segments = 0;
  int tasks = 0, reached = 0;
  std::vector<double> error_mm, time_s;  // every task's final error; reached tasks' time
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void PrintTable(const ArmsBenchOptions& opt, const std::vector<SizeRow>& rows) {
  std::printf(
      "defaults benchmark: preset %s, %lld tasks per size, seed %lld, fixed base, "
      "20 s each, reached = final error <= 5 mm\n",
      opt.preset.c_str(), opt.per_size, opt.seed);
  std::printf("%-9s %6s %8s %14s %13s %14s\n", "segments", "tasks", "reached", "median err mm",
              "worst err mm", "median time s");
  int tasks = 0, reached = 0;
  for (const SizeRow& r : rows) {
    tasks += r.tasks;
    reached += r.reached;
    const double worst = *std::max_element(r.error_mm.begin(), r.error_mm.end());
    char time[32] = "n/a";
    if (!r.time_s.empty()) std::snprintf(time, sizeof time, "%.2f", Median(r.time_s));
    std::printf("%-9d %6d %8d %14.2f %13.2f %14s\n", r.segments, r.tasks, r.reached,
                Median(r.error_mm), worst, time);
  }
  std::printf("all       %6d %8d (%.1f %%)\n", tasks, reached, 100.0 * reached / tasks);
}

void PrintJson(const ArmsBenchOptions& opt, const std::vector<SizeRow>& rows) {
  JsonWriter w(std::cout);
  w.BeginObject();
  w.Field("preset", opt.preset).Field("per_size", opt.per_size).Field("seed", opt.seed);
  w.Key("sizes").BeginArray();
  for (const SizeRow& r : rows) {
    w.BeginObject().Field("segments", r.segments).Field("tasks", r.tasks);
    w.Field("reached", r.reached).Field("median_error_mm", Median(r.error_mm));
    w.Key("median_time_s");
    r.time_s.empty() ? w.Null() : w.Value(Median(r.time_s));
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
  std::cout << "\n";
}

}  // namespace

int ArmsBench(const ArmsBenchOptions& opt) {
  ArmReachOptions arm;
  if (!ParsePlannerPreset(opt.preset, &arm.preset)) {
    std::cerr << "tendril bench: --preset must be arm or paper, got '" << opt.preset << "'\n";
    return kExitUsage;
  }
  if (opt.per_size < 1 || opt.per_size > 100000) {
    std::cerr << "tendril bench: --arms must be in 1..100000, got " << opt.per_size << "\n";
    return kExitUsage;
  }
  if (opt.seed < 0) {
    std::cerr << "tendril bench: --seed must be >= 0, got " << opt.seed << "\n";
    return kExitUsage;
  }
  std::vector<SizeRow> rows;
  for (int segments = 1; segments <= 5; ++segments) {
    SizeRow row;
    row.segments = segments;
    for (long long k = 1; k <= opt.per_size; ++k) {
      const auto seed = static_cast<std::uint64_t>(opt.seed * 1000000 + k);
      const ReachOutcome o = RunReach(ArmReachScenario(segments, seed, arm));
      ++row.tasks;
      row.reached += o.reached;
      row.error_mm.push_back(1e3 * o.final_error);
      if (o.reached) row.time_s.push_back(o.time_to_reach);
      std::fprintf(stderr, "\rsegments %d: task %lld/%lld", segments, k, opt.per_size);
    }
    rows.push_back(row);
  }
  std::fprintf(stderr, "\n");
  opt.json ? PrintJson(opt, rows) : PrintTable(opt, rows);
  return kExitOk;
}

}  // namespace tendril::app
