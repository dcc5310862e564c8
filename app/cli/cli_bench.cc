// `tendril bench`: planner cycle timings side by side (docs/CONVENTIONS.md, Command line). Records
// a run of the scenario (state and world of every cycle), then replays each planner over the
// recorded states on this thread, so the active repulsions are those of a real run. Prints a table
// in the style of the paper's Table II, or JSON with --json; heap allocations during the timed
// replay are counted by the binary's allocation hook. Obstacles of other kinds than the sphere
// come from the scenario's World advanced to each recorded time (its GeometryScene); `step_us`
// times the whole step: the world's advance, the planner and the run metrics.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/cli_bench_arms.h"
#include "app/cli/cli_bench_latency.h"
#include "app/cli/cli_bench_reach.h"
#include "app/cli/cli_bench_stream.h"
#include "app/cli/cli_bench_teleop.h"
#include "app/cli/commands.h"
#include "core/alloc/alloc_counter.h"
#include "core/base/config_error.h"
#include "core/base/json_writer.h"
#include "core/loop/run_metrics.h"
#include "core/loop/simulation.h"
#include "core/world/scenario_overrides.h"

namespace tendril::app {
namespace {

struct BenchOptions {
  std::string scenario = "a1-moving-obstacles";
  std::vector<std::string> sets;  // --set KEY=VALUE
  bool json = false;
  ReachBenchOptions reach;  // --reach, --seed, --shard, --json FILE, --reach-merge
  ArmsBenchOptions arms;    // --arms, --preset (and --seed)
  long long cycles = 20000;
  int repeats = 3;
  double wake_latency_s = 0;  // --wake-latency S
  double stream_seconds = 5;  // --stream: each timed part's length
  int teleop_events = 0;      // --teleop N
};

// The planner's input of one recorded cycle.
struct RecordedCycle {
  VecQ q;
  Vec3 tip, target;
  double time = 0;         // the simulation time of the state [s]
  int first_obstacle = 0;  // into Recording::obstacles
  int num_obstacles = 0;
};

struct Recording {
  std::vector<RecordedCycle> cycles;
  std::vector<Obstacle> obstacles;
  double dt = 0.001;
  int max_obstacles = 0;
};

// Runs the scenario and keeps every stride-th cycle, so that `max_cycles` states span it all.
bool Record(const Scenario& sc, long long max_cycles, Recording* rec, std::string* error) {
  Simulation sim(sc);
  if (!sim.Start(error)) return false;
  const long long total = sim.TotalCycles();
  const long long stride = std::max(1LL, total / std::max(1LL, max_cycles));
  rec->dt = sc.sim.dt;
  rec->cycles.reserve(static_cast<size_t>(std::min(total, max_cycles) + 1));
  for (long long c = 0; c < total && static_cast<long long>(rec->cycles.size()) < max_cycles; ++c) {
    sim.Step();
    if (c % stride != 0) continue;
    RecordedCycle r;
    r.q = sim.reading().q;
    r.tip = sim.reading().tip;
    r.target = sim.target();
    r.time = sim.time() - sc.sim.dt;  // the world the planner saw in that step
    r.first_obstacle = static_cast<int>(rec->obstacles.size());
    r.num_obstacles = static_cast<int>(sim.obstacles().size());
    rec->obstacles.insert(rec->obstacles.end(), sim.obstacles().begin(), sim.obstacles().end());
    rec->max_obstacles = std::max(rec->max_obstacles, r.num_obstacles);
    rec->cycles.push_back(r);
  }
  sim.Stop();
  return true;
}

struct PlannerTiming {
  std::string name;
  CycleTimeStats stats;
  CycleTimeStats step;  // world advance, planner and run metrics
  double mean_us = 0;
  long long allocations = 0;
  long long active_cycles = 0;  // cycles with at least one repulsion
};

// Replays one planner over the recording: a warm-up pass, then `repeats` timed passes.
PlannerTiming Replay(const std::string& name, const Scenario& sc, const PlannerParams& params,
                     const Recording& rec, int repeats) {
  PlannerWorkspace ws(sc.robot, std::max(1, rec.max_obstacles));
  PlannerMemory memory;
  World world(sc);
  auto scratch = std::make_unique<SceneQueryScratch>();
  RunMetrics metrics(sc.robot);
  std::vector<double> samples, steps;
  samples.reserve(rec.cycles.size() * repeats);
  steps.reserve(rec.cycles.size() * repeats);
  PlannerTiming t;
  t.name = name;
  double total_us = 0;
  for (int pass = 0; pass <= repeats; ++pass) {
    memory.Reset();
    const long long allocs_before = AllocationCount();
    for (const RecordedCycle& r : rec.cycles) {
      const auto s0 = std::chrono::steady_clock::now();
      world.Advance(r.time);
      PlannerInput in;
      in.q = &r.q;
      in.tip_measured = r.tip;
      in.target = r.target;
      in.obstacles = rec.obstacles.data() + r.first_obstacle;
      in.num_obstacles = r.num_obstacles;
      in.scene = world.scene();
      in.scene_scratch = scratch.get();
      in.scene_ids = world.scene_ids().data();
      in.dt = rec.dt;
      const auto t0 = std::chrono::steady_clock::now();
      PlanStep(sc.robot, params, in, &ws, &memory);
      const auto t1 = std::chrono::steady_clock::now();
      const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
      metrics.Add(r.q, ws.kin, r.tip, r.target, in.obstacles, in.num_obstacles, rec.dt, us, nullptr,
                  in.scene, scratch.get());
      const auto s1 = std::chrono::steady_clock::now();
      if (pass == 0) continue;  // warm-up
      samples.push_back(us);
      steps.push_back(std::chrono::duration<double, std::micro>(s1 - s0).count());
      total_us += us;
      if (ws.out.active_repulsions > 0 && pass == 1) ++t.active_cycles;
    }
    if (pass > 0) t.allocations += AllocationCount() - allocs_before;
  }
  t.mean_us = samples.empty() ? 0 : total_us / samples.size();
  t.stats = SummarizeCycleTimes(&samples);
  t.step = SummarizeCycleTimes(&steps);
  return t;
}

// Table II of the paper (Core i3 at 2.4 GHz): seconds per cycle, proposed / redundancy-based.
struct PaperRow {
  const char* scenario_case;
  double proposed_s, redundancy_s;
};
constexpr PaperRow kPaperA{"A", 0.2423, 1.1751};
constexpr PaperRow kPaperB{"B", 0.1841, 1.1050};

const PaperRow* PaperCase(const std::string& scenario) {
  if (scenario.rfind("a1-", 0) == 0 || scenario.rfind("a2-", 0) == 0) return &kPaperA;
  if (scenario.rfind("b-", 0) == 0) return &kPaperB;
  return nullptr;
}

void PrintTable(const Scenario& sc, const Recording& rec, const std::vector<PlannerTiming>& ts,
                long long cycles_timed, long long allocations, long long all_cycles) {
  const PaperRow* paper = PaperCase(sc.name);
  std::printf(
      "Planner cycle time: scenario %s%s%s, %zu recorded states, %lld timed cycles per "
      "planner, one thread\n",
      sc.name.c_str(), paper ? ", paper case " : "", paper ? paper->scenario_case : "",
      rec.cycles.size(), cycles_timed);
  std::printf("%-14s %10s %10s %10s %9s %13s %12s %12s\n", "planner", "median_us", "p99_us",
              "mean_us", "active_%", "paper_s", "speed-up", "step_med_us");
  for (const PlannerTiming& t : ts) {
    double paper_s = 0;
    if (paper && t.name == "pf") paper_s = paper->proposed_s;
    if (paper && t.name == "nullspace") paper_s = paper->redundancy_s;
    char paper_col[32] = "-", speedup[32] = "-";
    if (paper_s > 0) {
      std::snprintf(paper_col, sizeof paper_col, "%.4f", paper_s);
      std::snprintf(speedup, sizeof speedup, "%.0fx", paper_s * 1e6 / t.stats.median_us);
    }
    std::printf("%-14s %10.2f %10.2f %10.2f %9.1f %13s %12s %12.2f\n", t.name.c_str(),
                t.stats.median_us, t.stats.p99_us, t.mean_us,
                100.0 * t.active_cycles / std::max<size_t>(1, rec.cycles.size()), paper_col,
                speedup, t.step.median_us);
  }
  std::printf(
      "Paper, Table II (Core i3 2.4 GHz, s/cycle): A %.4f proposed / %.4f "
      "redundancy-based; B %.4f / %.4f. Speed-up = paper / our median.\n",
      kPaperA.proposed_s, kPaperA.redundancy_s, kPaperB.proposed_s, kPaperB.redundancy_s);
  std::printf(
      "pf_wholebody: pf with distance_from surface, psp_mode closest, slowdown, escape "
      "circulate; pf_paper (if the scenario's own mode differs): distance_from backbone, psp_mode "
      "fixed, no slowdown, escape none.\nstep_med_us: the whole step (world advance, planner, run "
      "metrics).\nheap allocations per cycle (counted): %.3g\n",
      static_cast<double>(allocations) / std::max(1LL, all_cycles));
}

void PrintJson(const Recording& rec, const std::vector<PlannerTiming>& ts, long long cycles_timed,
               long long allocations, long long all_cycles, const std::string& scenario) {
  JsonWriter w(std::cout);
  w.BeginObject();
  w.Field("scenario", scenario);
  w.Key("planners").BeginObject();
  for (const PlannerTiming& t : ts) {
    w.Key(t.name).BeginObject();
    w.Field("median_us", t.stats.median_us).Field("p99_us", t.stats.p99_us);
    w.Field("max_us", t.stats.max_us).Field("mean_us", t.mean_us);
    w.Field("step_median_us", t.step.median_us).Field("step_p99_us", t.step.p99_us);
    w.Field("allocations", t.allocations);
    w.EndObject();
  }
  w.EndObject();
  // An exact 0 when nothing allocated; otherwise the average over all planners' cycles.
  if (allocations == 0) {
    w.Field("allocations_per_cycle", 0);
  } else {
    w.Field("allocations_per_cycle", static_cast<double>(allocations) / all_cycles);
  }
  w.Field("allocations", allocations);
  w.Field("cycles", cycles_timed);
  w.Field("recorded_states", rec.cycles.size());
  w.EndObject();
  std::cout << "\n";
}

int Bench(const BenchOptions& opt) {
  Scenario sc;
  try {
    sc = LoadScenario(opt.scenario, opt.sets);
  } catch (const ConfigError& e) {
    std::cerr << "tendril bench: " << e.what() << "\n";
    return kExitUsage;
  }
  if (opt.cycles < 1 || opt.repeats < 1) {
    std::cerr << "tendril bench: --cycles and --repeats must be >= 1\n";
    return kExitUsage;
  }
  // The counting hook must be live, or "0 allocations" would mean nothing.
  const long long probe = AllocationCount();
  delete new volatile int(1);
  if (AllocationCount() == probe) {
    std::cerr << "tendril bench: the allocation-counting hook is not linked in\n";
    return kExitFault;
  }
  Recording rec;
  std::string error;
  if (!Record(sc, opt.cycles, &rec, &error)) {
    std::cerr << "tendril bench: plant failed to start: " << error << "\n";
    return kExitFault;
  }

  // The scenario's parameters under each method, and pf in the whole-body mode.
  std::vector<std::pair<std::string, PlannerParams>> planners;
  for (PlannerMethod m :
       {PlannerMethod::kPotentialField, PlannerMethod::kHardLimit, PlannerMethod::kNullSpace}) {
    PlannerParams p = sc.planner;
    p.method = m;
    planners.emplace_back(PlannerMethodName(m), p);
  }
  // A whole-body scenario is timed in the paper's mode too.
  PlannerParams paper = sc.planner;
  paper.method = PlannerMethod::kPotentialField;
  SetPaperMode(&paper);
  if (DescribeParamChanges(paper, planners.front().second) != "no change") {
    planners.emplace_back("pf_paper", paper);
  }
  PlannerParams whole = sc.planner;
  whole.method = PlannerMethod::kPotentialField;
  SetWholeBodyMode(&whole);
  planners.emplace_back("pf_wholebody", whole);

  std::vector<PlannerTiming> timings;
  long long allocations = 0, cycles_timed = 0;
  for (const auto& [name, params] : planners) {
    timings.push_back(Replay(name, sc, params, rec, opt.repeats));
    allocations += timings.back().allocations;
    cycles_timed = static_cast<long long>(rec.cycles.size()) * opt.repeats;
  }
  // Allocations are counted over the timed passes of every planner.
  const long long all_cycles = cycles_timed * static_cast<long long>(timings.size());
  if (opt.json) {
    PrintJson(rec, timings, cycles_timed, allocations, all_cycles, sc.name);
  } else {
    PrintTable(sc, rec, timings, cycles_timed, allocations, all_cycles);
  }
  return kExitOk;
}

}  // namespace

void AddBenchCommand(CLI::App& app, int* exit_code) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Planner cycle timings over a recorded run, side by side with the paper's Table II");
  cmd->add_option("--scenario", opt->scenario, "Scenario name in config/scenarios, or a file")
      ->capture_default_str();
  AddSetOption(cmd, &opt->sets);
  cmd->add_option("--json", opt->reach.json_file,
                  "Print JSON instead of the table; with --reach: write the per-task JSON lines "
                  "to FILE ('-': to stdout instead of the table)")
      ->expected(0, 1);
  cmd->add_option("--reach", opt->reach.tasks,
                  "Reach benchmark of N random reachable tasks in every mode (Global guide)");
  cmd->add_option("--seed", opt->reach.seed, "Reach benchmark: task seed")->capture_default_str();
  cmd->add_option("--shard", opt->reach.shard,
                  "Reach benchmark: run only shard I of K (tasks k with k % K == I - 1)");
  cmd->add_option("--task", opt->reach.task,
                  "Reach benchmark: run only task K of 1..N (details of each run on stderr)");
  cmd->add_option("--mode", opt->reach.mode,
                  "Reach benchmark: run only this mode (pf-paper, pf-wholebody, hardlimit, "
                  "nullspace, guided-wholebody, pf-wholebody-nslimit)");
  cmd->add_option("--save-scenario", opt->reach.save_scenario,
                  "Reach benchmark, with --task K: write the task's scenario (in the first mode "
                  "run) to FILE, for tendril run --scenario FILE");
  cmd->add_option("--reach-merge", opt->reach.merge,
                  "Reach benchmark: join the JSON lines of shards into one table")
      ->expected(1, -1);
  cmd->add_option("--arms", opt->arms.per_size,
                  "Defaults benchmark: N random reachable targets on random arms of each size "
                  "of 1-5 segments (50-250 mm), fixed base, no tuned key");
  cmd->add_option("--preset", opt->arms.preset, "Defaults benchmark: planner preset arm | paper")
      ->capture_default_str();
  cmd->add_option("--cycles", opt->cycles, "Recorded states replayed per planner")
      ->capture_default_str();
  cmd->add_option("--repeats", opt->repeats, "Timed passes over the recorded states")
      ->capture_default_str();
  cmd->add_option("--wake-latency", opt->wake_latency_s,
                  "Instead: run the planner's 1 kHz loop empty for S seconds at its priority and "
                  "print how late this machine wakes it");
  cmd->add_flag("--stream",
                "Instead: measure the network interface on loopback (docs/INTERFACE.md, Numbers)");
  cmd->add_option("--stream-seconds", opt->stream_seconds,
                  "--stream: length of the publication and 1,000 requests/s parts [s]")
      ->capture_default_str();
  cmd->add_option("--teleop", opt->teleop_events,
                  "Instead: send N SpaceMouse events from a fake spacenavd and print how long each "
                  "takes to reach the planner (docs/TELEOP.md, Latency)");
  cmd->callback([cmd, opt, exit_code] {
    if (cmd->count("--teleop")) {
      *exit_code = TeleopLatencyBench(opt->teleop_events, cmd->count("--json") > 0);
      return;
    }
    if (cmd->count("--stream")) {
      const std::string sc = cmd->count("--scenario") ? opt->scenario : "a1-moving-obstacles";
      *exit_code = StreamBench(sc, opt->stream_seconds, cmd->count("--json") > 0);
      return;
    }
    if (cmd->count("--wake-latency")) {
      *exit_code = WakeLatencyBench(opt->wake_latency_s, cmd->count("--json") > 0);
      return;
    }
    if (cmd->count("--arms")) {
      opt->arms.seed = opt->reach.seed;
      opt->arms.json = cmd->count("--json") > 0;
      *exit_code = ArmsBench(opt->arms);
      return;
    }
    if (cmd->count("--preset")) {
      std::cerr << "tendril bench: --preset belongs to --arms N\n";
      *exit_code = kExitUsage;
      return;
    }
    const bool reach = cmd->count("--reach") > 0 || !opt->reach.merge.empty();
    if (!reach && (cmd->count("--seed") || cmd->count("--shard") || cmd->count("--task") ||
                   cmd->count("--mode") || cmd->count("--save-scenario"))) {
      std::cerr << "tendril bench: --seed, --shard, --task, --mode and --save-scenario belong to "
                   "--reach N\n";
      *exit_code = kExitUsage;
      return;
    }
    if (reach) {
      if (cmd->count("--json") && opt->reach.json_file.empty()) opt->reach.json_file = "-";
      *exit_code = ReachBench(opt->reach);
      return;
    }
    opt->json = cmd->count("--json") > 0;
    if (!opt->reach.json_file.empty()) {
      std::cerr << "tendril bench: --json takes a file only with --reach\n";
      *exit_code = kExitUsage;
      return;
    }
    *exit_code = Bench(*opt);
  });
}

}  // namespace tendril::app
