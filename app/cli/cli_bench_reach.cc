// `tendril bench --reach N [--seed S] [--shard I/K | --task K] [--mode M] [--json FILE]
// [--save-scenario FILE]` and `--reach-merge FILES...` (docs/CONVENTIONS.md, Global guide: reach
// benchmark). Task k (1..N) of seed S is GenerateReachTask's task S * 1000000 + k from
// wholebody-demo's start; shard I/K runs the tasks with k % K == I - 1, --task K only task K.
// Each task runs in every mode (or --mode's) for 20 s; one JSON line per task and mode.
#include "app/cli/cli_bench_reach.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "core/base/config_error.h"
#include "core/base/exit_codes.h"
#include "core/loop/reach_record.h"

namespace tendril::app {
namespace {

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
      if (!ParseReachRecord(line, &r, &error)) {
        std::cerr << "tendril bench: " << file << ":" << n << ": " << error << "\n";
        return kExitUsage;
      }
      records.push_back(std::move(r));
    }
  }
  std::printf("%zu task runs from %zu files\n", records.size(), opt.merge.size());
  std::fputs(ReachTable(records).c_str(), stdout);
  return kExitOk;
}

ReachRecord RunOne(const Scenario& base, const ReachTask& task, long long k, ReachMode mode,
                   bool verbose) {
  const ReachOutcome o = RunReach(ReachModeScenario(base, task, mode));
  if (verbose) {  // --task: what a single run needs to be understood
    std::fprintf(stderr,
                 "task %lld %s: %s, final error %.2f mm, min clearance %.2f mm, plans %d "
                 "(replans %d, failures %d)%s%s\n",
                 k, ReachModeName(mode), o.reached ? "reached" : "missed", o.final_error * 1e3,
                 o.min_clearance * 1e3, o.plans, o.replans, o.failures,
                 o.guide_message.empty() ? "" : ", last: ", o.guide_message.c_str());
  }
  return MakeReachRecord(k, mode, o);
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
    const ReachTask task = ReachTaskOfSeed(base, opt.seed, k);
    if (!opt.save_scenario.empty() &&
        !SaveTaskScenario(opt, ReachModeScenario(base, task, modes.front())))
      return kExitUsage;
    for (ReachMode m : modes) {
      records.push_back(RunOne(base, task, k, m, opt.task != 0));
      if (file.is_open()) WriteReachRecord(file, records.back());
      if (lines_to_stdout) WriteReachRecord(std::cout, records.back());
      file.flush();
    }
    ++done;
    std::fprintf(stderr, "task %lld (%lld/%lld of shard %d/%d)\n", k, done, mine, shard, shards);
  }
  if (!lines_to_stdout) {
    std::printf("reach benchmark: %lld tasks, seed %lld, shard %d/%d, 20 s each, mu 0.25\n", done,
                opt.seed, shard, shards);
    std::fputs(ReachTable(records).c_str(), stdout);
  }
  return kExitOk;
}

}  // namespace tendril::app
