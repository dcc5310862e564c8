// `tendril run`: a scenario headless, with a JSON summary, an optional per-cycle CSV and a
// progress bar on a terminal (docs/CONVENTIONS.md, Command line).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <new>
#include <thread>

#include "app/cli/cli_parse.h"
#include "app/cli/commands.h"
#include "app/headless/sim_frames.h"
#include "app/plant/link_record.h"
#include "app/plant/plant_session.h"
#include "core/base/config_error.h"
#include "core/estimate/observer_estimator.h"
#include "core/geometry/arc.h"
#include "core/loop/reach_verdict.h"
#include "core/loop/run_summary.h"
#include "core/loop/simulation.h"
#include "core/record/recording.h"
#include "core/world/scenario_overrides.h"

namespace tendril::app {
namespace {

struct RunOptions {
  std::string scenario;
  std::vector<std::string> sets;  // --set KEY=VALUE
  std::string planner;
  double duration = 0;
  std::string csv;
  std::string screenshots;
  double every = 1.0;
  std::string size = "1280x720";
  std::string plant = "sim";
  std::string robot;     // --robot: the same arm from another robot file (e.g. its plant_model)
  std::string estimate;  // --estimate: model | observer (default: the file's)
  std::string record;
  PlantSessionOptions devices;  // --plant, --tracker, --motors, --fault, --rearm-after
};

void WriteCsvHeader(std::ostream& os, const Simulation& sim) {
  os << "time";
  const int n = sim.robot().dof();
  static const char* base[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < n; ++i) {
    if (i < kBaseDof)
      os << ",base_" << base[i];
    else
      os << ",l" << (i - kBaseDof) / 3 + 1 << (i - kBaseDof) % 3 + 1;
  }
  os << ",tip_x,tip_y,tip_z,target_x,target_y,target_z,tip_error";
  // Every obstacle of every kind, in world order, named by its id as the GUI names it.
  for (const WorldObstacle& o : sim.world().obstacles()) {
    os << ",obs" << o.id + 1 << "_body_m,obs" << o.id + 1 << "_target_m";
  }
  os << ",w,slowdown,local_minimum,escaping,hold\n";
}

void WriteCsvRow(std::ostream& os, const Simulation& sim) {
  // The state the planner saw this cycle (reading_) and the world it planned in.
  const PlantReading& r = sim.reading();
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    os << buf;
  };
  std::snprintf(buf, sizeof buf, "%.6f", r.time_s);
  os << buf;
  for (int i = 0; i < r.q.size(); ++i) num(r.q[i]);
  for (int i = 0; i < 3; ++i) num(r.tip[i]);
  for (int i = 0; i < 3; ++i) num(sim.target()[i]);
  num((r.tip - sim.target()).norm());
  // The spheres as planned; every other kind by its exact distance (its scene's) to the
  // body's surface and from its frame's origin to the target.
  const World& world = sim.world();
  size_t sphere = 0;
  int scene_id = 0;  // the scene holds the other kinds in world order (World::BuildScene)
  static GeometryScratch scratch;  // large; the CLI writes rows from one thread
  for (int i = 0; i < world.num_obstacles(); ++i) {
    const WorldObstacle& o = world.obstacles()[i];
    if (o.kind() == ObstacleKind::kSphere) {
      const Obstacle& ob = sim.obstacles()[sphere++];
      num(BodyObstacleDistance(sim.robot(), sim.kinematics(), ob).surface);
      num((ob.center - sim.target()).norm() - ob.radius);
      continue;
    }
    double body = std::numeric_limits<double>::infinity();
    for (int seg = 0; seg < sim.robot().num_segments() && world.scene(); ++seg) {
      GeometryHit hit;
      const Arc arc = SegmentArc(sim.kinematics(), seg, sim.robot().segments[seg].body_radius);
      if (world.scene()->ArcObstacleDistance(arc, scene_id, 1e9, &scratch, &hit)) {
        body = std::min(body, hit.distance);
      }
    }
    ++scene_id;
    num(body);
    num((o.At(world.time()) - sim.target()).norm());
  }
  const PlannerOutput& po = sim.planner_output();
  num(po.w);
  num(po.slowdown_scale);
  os << "," << (po.local_minimum ? 1 : 0) << "," << (po.escaping ? 1 : 0) << ","
     << (sim.holding() ? 1 : 0) << "\n";
}

// Runs that cannot be carried out: more cycles than a run can hold, CSV files or frame series
// beyond what a disk takes. Checked before anything is allocated (docs/CONVENTIONS.md, Command
// line: bad input exits 2, never an abort).
constexpr double kMaxCycles = 1e9;   // 11.6 days of real time at 1 kHz
constexpr double kMaxCsvRows = 1e8;  // some 30 GB of CSV
constexpr double kMaxScreenshots = 1e5;

bool CheckRunSize(const RunOptions& opt, const Scenario& sc, std::string* error) {
  const double cycles = sc.sim.duration / sc.sim.dt;
  char buf[320];
  if (!(sc.sim.duration > 0) || !std::isfinite(cycles) || cycles > kMaxCycles) {
    std::snprintf(buf, sizeof buf,
                  "--duration %g s at dt %g s is %.3g cycles; a run takes at most %.0e (and a "
                  "duration > 0)",
                  sc.sim.duration, sc.sim.dt, cycles, kMaxCycles);
    *error = buf;
    return false;
  }
  if (!opt.csv.empty() && cycles > kMaxCsvRows) {
    std::snprintf(buf, sizeof buf,
                  "--csv: %.3g rows (one per cycle) is more than the %.0e a CSV may have; "
                  "shorten --duration or use --record",
                  cycles, kMaxCsvRows);
    *error = buf;
    return false;
  }
  if (!opt.screenshots.empty()) {
    if (!(opt.every > 0) || !std::isfinite(opt.every)) {
      *error = "--every must be a finite number of seconds > 0";
      return false;
    }
    const double frames = sc.sim.duration / opt.every;
    if (frames > kMaxScreenshots) {
      std::snprintf(buf, sizeof buf,
                    "--every %g s over %g s is %.3g frames; at most %.0e (raise --every)",
                    opt.every, sc.sim.duration, frames, kMaxScreenshots);
      *error = buf;
      return false;
    }
  }
  return true;
}

// The run's outcome for the summary and the exit code (docs/CONVENTIONS.md, Exit codes): a run
// that ends in HOLD, or had faults it was not re-armed from, is a runtime fault (3).
struct RunOutcome {
  bool ended_in_hold = false;
  int faults = 0;
  int rearms = 0;
  std::string reason;
  int exit_code = kExitOk;
};

RunOutcome Outcome(const Simulation& sim, const PlantSession& session) {
  RunOutcome o;
  o.ended_in_hold = sim.holding();
  o.faults = static_cast<int>(sim.faults().size());
  o.rearms = session.rearms();
  if (o.ended_in_hold) {
    const std::string first = sim.faults().empty() ? "" : sim.faults().back().name();
    o.reason = "ended in HOLD" + (first.empty() ? std::string() : " (" + first + ")");
    o.exit_code = kExitFault;
  } else if (o.faults > 0 && o.rearms == 0) {
    o.reason = "faults, not re-armed";
    o.exit_code = kExitFault;
  } else if (o.faults > 0) {
    o.reason = "re-armed after faults";
  } else {
    o.reason = "completed";
  }
  return o;
}

void Progress(long long done, long long total, int* last_percent) {
  const int pct = static_cast<int>(100 * done / std::max(1LL, total));
  if (pct == *last_percent) return;
  *last_percent = pct;
  const int width = 40, fill = pct * width / 100;
  std::cerr << "\r[" << std::string(fill, '#') << std::string(width - fill, '.') << "] " << pct
            << "% " << std::flush;
  if (pct == 100) std::cerr << "\n";
}

// --robot and --estimate on the scenario; false after printing why.
bool ApplyRobotOverrides(const RunOptions& opt, Scenario* sc) {
  if (!opt.estimate.empty() && !ParseEstimateMode(opt.estimate, &sc->sim.estimate)) {
    std::cerr << "tendril run: --estimate: '" << opt.estimate << "' is not model or observer\n";
    return false;
  }
  if (opt.robot.empty()) return true;
  RobotModel robot;
  try {
    robot = LoadRobotModel(opt.robot);
  } catch (const ConfigError& e) {
    std::cerr << "tendril run: --robot: " << e.what() << "\n";
    return false;
  }
  if (robot.dof() != sc->robot.dof()) {
    std::cerr << "tendril run: --robot: '" << robot.name << "' has " << robot.dof()
              << " actuators, the scenario's robot '" << sc->robot.name << "' " << sc->robot.dof()
              << "\n";
    return false;
  }
  sc->robot = std::move(robot);
  sc->robot_name = opt.robot;
  return true;
}

// The scenario with the command line's overrides, checked: false with *rc (exit code) on error.
bool LoadRunScenario(const RunOptions& opt, Scenario* sc, int* rc) {
  *rc = kExitUsage;
  try {
    *sc = LoadScenario(opt.scenario, opt.sets);
  } catch (const ConfigError& e) {
    std::cerr << "tendril run: " << e.what() << "\n";
    return false;
  }
  if (!opt.planner.empty() && !ParsePlannerMethod(opt.planner, &sc->planner.method)) {
    std::cerr << "tendril run: --planner: unknown method '" << opt.planner
              << "' (pf, hardlimit, nullspace)\n";
    return false;
  }
  if (opt.duration < 0 || !std::isfinite(opt.duration)) {
    std::cerr << "tendril run: --duration must be a finite number of seconds > 0\n";
    return false;
  }
  if (opt.duration > 0) sc->sim.duration = opt.duration;
  if (!ApplyRobotOverrides(opt, sc)) return false;
  std::string size_error;
  if (!CheckRunSize(opt, *sc, &size_error)) {
    std::cerr << "tendril run: " << size_error << "\n";
    return false;
  }
  return true;
}

// What a run writes besides its summary: --csv rows and --screenshots frames (OSMesa).
struct RunOutputs {
  std::ofstream csv;
  std::unique_ptr<SimFrameRecorder> frames;
  double next_frame = 0;  // the first frame shows the first cycle
  int frame_index = 0;
  LinkRecorder links;  // device plants: the link counts into the recording
  bool recording_failure_told = false;
  // On a plant that is not the model: the planner's belief against the true body, worst cycle.
  bool has_truth = false;
  BeliefError worst_belief;
};

// The belief the planner planned on this cycle (the model's or the observer's kinematics)
// against the plant's true body after the cycle (one cycle of motion later, at most tendon speed
// times dt apart).
void AccountBelief(const Simulation& sim, RunOutputs* out) {
  const TrueBody* truth = sim.plant().true_body();
  if (!truth) return;
  const BeliefError e = BeliefErrorAgainst(sim.robot(), sim.kinematics(), *truth);
  out->has_truth = true;
  out->worst_belief.tip = std::max(out->worst_belief.tip, e.tip);
  out->worst_belief.backbone = std::max(out->worst_belief.backbone, e.backbone);
}

// The "estimate" object of the summary: what the planner planned on, how far that was from the
// true body, and the observer's innovation and covariance. Only on runs that have one of them,
// so the summaries of the paper's scenarios keep their keys.
void WriteEstimateFields(JsonWriter& w, const Simulation& sim, const PlantSession& session,
                         const RunOutputs& out) {
  const auto* obs = dynamic_cast<const ObserverEstimator*>(sim.estimator());
  const devices::PrototypePlant* device = session.device();
  if (!obs && !out.has_truth && !device) return;
  w.Key("estimate");
  w.BeginObject();
  w.Field("mode", obs ? "observer" : "model");
  w.Field("plant", sim.plant().Name());
  if (out.has_truth) {
    w.Field("max_belief_tip_error", out.worst_belief.tip);
    w.Field("max_belief_backbone_error", out.worst_belief.backbone);
  }
  if (obs) {
    const ObserverStats& s = obs->stats();
    w.Field("frames", s.frames);
    w.Field("innovation_max", s.max_innovation);
    w.Field("innovation_rms", s.InnovationRms());
    w.Field("nis_max", s.max_nis);
    w.Field("model_disagreement_max", s.max_disagreement);
    w.Field("offset_sigma_last", s.last_sigma);
    w.Field("offset_sigma_max", s.max_sigma);
    w.Field("mismatch", obs->mismatch());
  }
  if (device) {
    // The last homing from the tracker (at start, or at the last re-arm).
    const HomingResult h = device->last_homing();
    w.Key("homing");
    w.BeginObject();
    w.Field("ok", h.ok);
    w.Field("prior_tip_error", h.prior_tip_error);
    w.Field("position_residual", h.position_residual);
    w.Field("axis_residual", h.axis_residual);
    w.Field("max_tendon_change", h.max_tendon_change);
    w.EndObject();
  }
  w.EndObject();
}

bool OpenRunOutputs(const RunOptions& opt, RunOutputs* out, int* rc) {
  *rc = kExitUsage;
  if (!opt.csv.empty()) {
    out->csv.open(opt.csv);
    if (!out->csv) {
      std::cerr << "tendril run: --csv: cannot write '" << opt.csv << "'\n";
      return false;
    }
  }
  if (opt.screenshots.empty()) return true;
  std::string error;
  ScreenshotOptions shot;
  if (!ParseSize(opt.size, &shot.width, &shot.height, &error)) {
    std::cerr << "tendril run: " << error << "\n";
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(opt.screenshots, ec);
  if (ec) {
    std::cerr << "tendril run: --screenshots: cannot create '" << opt.screenshots
              << "': " << ec.message() << "\n";
    return false;
  }
  out->frames = SimFrameRecorder::Create(shot, SceneStyle(), &error);
  if (!out->frames) {
    std::cerr << "tendril run: --screenshots: " << error << "\n";
    *rc = kExitFault;
    return false;
  }
  return true;
}

// The plant and the Simulation on it, started: null with *rc on error.
std::unique_ptr<Simulation> StartRunSimulation(const RunOptions& opt, const Scenario& sc,
                                               PlantSession* session, int* rc) {
  std::string error;
  bool usage = false;
  PlantSessionOptions devices = opt.devices;
  devices.plant = opt.plant;
  if (!session->Open(devices, sc, &error, &usage)) {
    std::cerr << "tendril run: " << error << "\n";
    *rc = usage ? kExitUsage : kExitFault;
    return nullptr;
  }
  // The run's metrics reserve one entry per cycle up front: a run the machine cannot hold is
  // refused here rather than aborting.
  std::unique_ptr<Simulation> sim;
  try {
    sim = std::make_unique<Simulation>(sc, session->TakePlant());
  } catch (const std::bad_alloc&) {
    std::cerr << "tendril run: not enough memory for " << std::llround(sc.sim.duration / sc.sim.dt)
              << " cycles; shorten --duration\n";
    *rc = kExitUsage;
    return nullptr;
  }
  sim->SetEstimator(MakeStateEstimator(sc.sim.estimate, sim->robot()));
  if (!sim->Start(&error)) {
    std::cerr << "tendril run: plant failed to start: " << error << "\n";
    *rc = kExitFault;
    return nullptr;
  }
  return sim;
}

// A failed recording is told at once, once; the run goes on (exit code 4 at its end).
void TellRecordingFailure(const RecordingWriter& recorder, long long cycles_run, RunOutputs* out) {
  if (out->recording_failure_told || !recorder.failed()) return;
  out->recording_failure_told = true;
  std::cerr << "tendril run: " << DescribeRecordingFailure(recorder.sink(), cycles_run) << "\n";
}

// Every cycle of the run (device plants in real time, one cycle per dt), with its CSV row,
// recording and frames and a progress bar on a terminal. False (exit 3) if a frame fails.
bool RunCycles(const RunOptions& opt, const Scenario& sc, PlantSession* session, Simulation* sim,
               RecordingWriter* recorder, RunOutputs* out) {
  const long long total = sim->TotalCycles();
  const bool tty = isatty(STDERR_FILENO);
  int last_pct = -1;
  // Real time on a device plant: a normal thread can wait 100 ms for a CPU on a loaded machine,
  // as long as the drive link allows between commands (docs/DEVICES.md, Decisions: Threads).
  session->PreparePlannerThread();
  const auto wall0 = std::chrono::steady_clock::now();
  std::string error;
  for (long long c = 0; c < total; ++c) {
    if (session->realtime()) {
      std::this_thread::sleep_until(wall0 + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                std::chrono::duration<double>(c * sc.sim.dt)));
    }
    session->BeforeStep(*sim);
    sim->Step();
    session->AfterStep(*sim);
    if (out->csv.is_open()) WriteCsvRow(out->csv, *sim);
    recorder->WriteCycle(*sim);
    out->links.AfterCycle(sim->plant(), sim->time(), recorder);
    TellRecordingFailure(*recorder, c + 1, out);
    AccountBelief(*sim, out);
    if (out->frames) {
      out->frames->Observe(*sim);
      if (sim->time() + 1e-9 >= out->next_frame || c + 1 == total) {
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%04d_t%07.3f.png", out->frame_index++,
                      sim->time());
        if (!out->frames->Write(*sim, opt.screenshots + name, &error)) {
          std::cerr << "tendril run: " << error << "\n";
          return false;
        }
        out->next_frame += opt.every;
      }
    }
    if (tty && (c % 256 == 0 || c + 1 == total)) Progress(c + 1, total, &last_pct);
  }
  return true;
}

int RunScenario(const RunOptions& opt) {
  Scenario sc;
  RunOutputs out;
  int rc = kExitOk;
  if (!LoadRunScenario(opt, &sc, &rc) || !OpenRunOutputs(opt, &out, &rc)) return rc;
  PlantSession session;
  std::unique_ptr<Simulation> sim_holder = StartRunSimulation(opt, sc, &session, &rc);
  if (!sim_holder) return rc;
  Simulation& sim = *sim_holder;
  if (out.csv.is_open()) WriteCsvHeader(out.csv, sim);
  RecordingWriter recorder;
  std::string error;
  if (!opt.record.empty() && !recorder.Open(opt.record, sim, &error)) {
    std::cerr << "tendril run: --record: " << error << "\n";
    return kExitUsage;
  }
  if (!RunCycles(opt, sc, &session, &sim, &recorder, &out)) return kExitFault;
  out.links.Final(sim.plant(), sim.time(), &recorder);
  sim.Stop();
  session.Close();
  recorder.Close();  // its last flush may fail too
  TellRecordingFailure(recorder, recorder.cycles_written(), &out);
  RunSummaryExtras extras;
  extras.faults = [&](JsonWriter& w) { session.WriteFaults(w, sim); };
  const RunOutcome outcome = Outcome(sim, session);
  extras.fields = [&](JsonWriter& w) {
    session.WriteFields(w);
    w.Field("ended_in_hold", outcome.ended_in_hold);
    w.Field("rearms", outcome.rearms);
    w.Field("exit_reason", outcome.reason);
    w.Field("exit_code", outcome.exit_code);
    WriteEstimateFields(w, sim, session, out);
  };
  WriteRunSummary(std::cout, sim, &extras);
  if (outcome.exit_code != kExitOk) std::cerr << "tendril run: " << outcome.reason << "\n";
  const ReachVerdict verdict = JudgeReach(sim);
  if (verdict.judged && !verdict.reached) {
    std::fprintf(stderr,
                 "tendril run: warning: target not reached (%.1f mm off, tolerance %.1f mm): %s\n",
                 1e3 * verdict.error, 1e3 * verdict.tolerance, verdict.reason);
  }
  if (outcome.exit_code == kExitOk && recorder.failed()) return kExitRecordingFailed;
  return outcome.exit_code;
}

}  // namespace

void AddRunCommand(CLI::App& app, int* exit_code) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario headless and print a JSON summary");
  cmd->add_option("--scenario", opt->scenario, "Scenario name in config/scenarios, or a file")
      ->required();
  AddSetOption(cmd, &opt->sets);
  cmd->add_option("--planner", opt->planner, "pf | hardlimit | nullspace (default: the file's)");
  cmd->add_option("--duration", opt->duration, "Simulated duration [s] (default: the file's)");
  cmd->add_option("--csv", opt->csv, "Write the per-cycle series to this CSV file");
  cmd->add_option("--screenshots", opt->screenshots, "Write PNG frames into this folder");
  cmd->add_option("--every", opt->every, "Seconds between screenshots")->capture_default_str();
  cmd->add_option("--size", opt->size, "Screenshot size WxH")->capture_default_str();
  cmd->add_option("--record", opt->record, "Record every cycle and event to this file");
  cmd->add_option("--plant", opt->plant, "sim | emulator | prototype")->capture_default_str();
  cmd->add_option(
      "--robot", opt->robot,
      "The scenario's arm from another robot file of as many actuators (e.g. "
      "paper-sim-realistic: its plant_model makes `sim` a plant that is not the model)");
  cmd->add_option("--estimate", opt->estimate,
                  "model | observer: what the planner plans on (default: the file's sim.estimate)");
  cmd->add_option("--tracker", opt->devices.tracker,
                  "--plant prototype: the Aurora's serial device");
  cmd->add_option("--motors", opt->devices.motors,
                  "--plant prototype: the EPOS4 line's serial device");
  cmd->add_option("--fault", opt->devices.faults,
                  "Inject NAME@T[+D] (repeatable): tracker-unplug, crc-errors, stale-frames, "
                  "tracker-error-reply, obstacle-coil-missing, motor-timeout, drive-fault, "
                  "reply-jitter, motor-silence, planner-nan, planner-stall");
  cmd->add_option("--rearm-after", opt->devices.rearm_after,
                  "Re-arm (as the operator) this many seconds after the last fault cleared");
  cmd->callback([opt, exit_code] { *exit_code = RunScenario(*opt); });
}

}  // namespace tendril::app
