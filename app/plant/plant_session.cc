#include "app/plant/plant_session.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <thread>

#include "devices/realtime.h"

namespace tendril::app {
namespace {

// The faults --fault plays on the planner's side (the device emulators play the others).
enum class PlannerFault { kNone, kNan, kStall };
struct PlannerFaultName {
  PlannerFault fault;
  const char* name;
};
constexpr PlannerFaultName kPlannerFaults[] = {{PlannerFault::kNan, "planner-nan"},
                                               {PlannerFault::kStall, "planner-stall"}};

PlannerFault ParsePlannerFault(const std::string& name) {
  for (const PlannerFaultName& f : kPlannerFaults) {
    if (name == f.name) return f.fault;
  }
  return PlannerFault::kNone;
}

}  // namespace

struct PlantSession::Injection {
  std::string name;
  bool device = false;  // an emulator fault (else a planner fault)
  emulator::EmulatorFault fault{};
  PlannerFault planner = PlannerFault::kNone;
  double at_s = 0, duration_s = 0.5;
  bool active = false, done = false;
  double injected_at_s = -1, detected_at_s = -1, hold_at_s = -1;
  // For an absence (frames stale or lost), the last good frame: a frame already on its way
  // when the fault was set still arrives good, and the fault's onset is after it.
  double last_good_s = -1;
  std::string detected_as, detail;
};

// Stands between the planner and the plant to play planner faults: a NaN in the command, or
// a planner that stops calling for a while.
class PlantSession::InjectingPlant : public Plant {
 public:
  InjectingPlant(std::unique_ptr<Plant> inner, std::string name)
      : inner_(std::move(inner)), name_(std::move(name)) {}
  const char* Name() const override { return name_.c_str(); }
  bool Start(std::string* error) override { return inner_->Start(error); }
  void Stop() override { inner_->Stop(); }
  PlantStatus Read(PlantReading* r) override { return inner_->Read(r); }
  const TrueBody* true_body() const override { return inner_->true_body(); }
  bool measures_model_tip() const override { return inner_->measures_model_tip(); }
  bool link_stats(LinkStats* stats) const override { return inner_->link_stats(stats); }
  double clock_s() const override { return inner_->clock_s(); }
  bool held() const override { return inner_->held(); }
  void RequestRearm() override { inner_->RequestRearm(); }
  RearmProgress PollRearm(std::string* error) override { return inner_->PollRearm(error); }
  PlantStatus Command(const VecQ& qdot, double dt) override {
    if (stall_s_ > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(stall_s_));
      stall_s_ = 0;
    }
    if (!nan_) return inner_->Command(qdot, dt);
    VecQ bad = qdot;
    bad[bad.size() - 1] = std::numeric_limits<double>::quiet_NaN();
    return inner_->Command(bad, dt);
  }
  void SetNan(bool on) { nan_ = on; }
  void Stall(double seconds) { stall_s_ = seconds; }

 private:
  std::unique_ptr<Plant> inner_;
  std::string name_;  // as chosen with --plant
  bool nan_ = false;
  double stall_s_ = 0;
};

std::vector<std::string> FaultNames() {
  std::vector<std::string> out;
  for (int i = 0; i < static_cast<int>(emulator::EmulatorFault::kCount); ++i) {
    out.push_back(emulator::EmulatorFaultName(static_cast<emulator::EmulatorFault>(i)));
  }
  for (const PlannerFaultName& f : kPlannerFaults) out.push_back(f.name);
  return out;
}

PlantSession::PlantSession() = default;
PlantSession::~PlantSession() { Close(); }

bool PlantSession::Open(const PlantSessionOptions& options, const Scenario& sc, std::string* error,
                        bool* usage) {
  options_ = options;
  *usage = true;
  PlantRequest request;
  if (!ParsePlantKind(options.plant, &request.kind)) {
    *error = "--plant: unknown plant '" + options.plant + "' (sim, emulator, prototype)";
    return false;
  }
  kind_ = request.kind == PlantKind::kSim        ? Kind::kSim
          : request.kind == PlantKind::kEmulator ? Kind::kEmulator
                                                 : Kind::kPrototype;
  if (kind_ == Kind::kPrototype && (options.tracker.empty() || options.motors.empty())) {
    *error = "--plant prototype needs --tracker DEV and --motors DEV";
    return false;
  }
  request.tracker = options.tracker;
  request.motors = options.motors;
  if (!CheckPlantRequest(request, sc.robot, error)) {
    *error = "--plant " + options.plant + ": " + *error;
    return false;
  }
  // --fault NAME@T[+D]
  for (const std::string& spec : options.faults) {
    Injection inj;
    const size_t at = spec.find('@');
    inj.name = spec.substr(0, at);
    const std::string when = at == std::string::npos ? "" : spec.substr(at + 1);
    char* end = nullptr;
    inj.at_s = std::strtod(when.c_str(), &end);
    if (when.empty() || end == when.c_str() || !(inj.at_s >= 0) || !std::isfinite(inj.at_s)) {
      *error = "--fault '" + spec + "': expected NAME@T or NAME@T+D with T >= 0 in seconds";
      return false;
    }
    if (*end == '+') {
      const char* d = end + 1;
      inj.duration_s = std::strtod(d, &end);
      if (end == d || !(inj.duration_s > 0) || !std::isfinite(inj.duration_s)) {
        *error = "--fault '" + spec + "': duration D must be > 0";
        return false;
      }
    }
    if (*end != '\0') {
      *error = "--fault '" + spec + "': trailing '" + std::string(end) + "'";
      return false;
    }
    inj.device = emulator::ParseEmulatorFault(inj.name, &inj.fault);
    inj.planner = ParsePlannerFault(inj.name);
    if (!inj.device && inj.planner == PlannerFault::kNone) {
      std::string names;
      for (const auto& n : FaultNames()) names += (names.empty() ? "" : ", ") + n;
      *error = "--fault: unknown fault '" + inj.name + "' (" + names + ")";
      return false;
    }
    if (inj.device && kind_ != Kind::kEmulator) {
      *error = "--fault " + inj.name + " is played by the device emulators: use --plant emulator";
      return false;
    }
    if (inj.planner == PlannerFault::kStall && kind_ == Kind::kSim) {
      *error = "--fault planner-stall needs a real-time plant (--plant emulator)";
      return false;
    }
    injections_.push_back(inj);
  }

  *usage = false;
  if (kind_ == Kind::kSim && injections_.empty()) return true;  // Simulation builds its own
  request.start_q = sc.initial_q;
  request.tracker_noise = sc.sim.tracker_noise;
  request.seed = sc.sim.seed;
  request.has_obstacle = !sc.obstacles.empty();
  if (request.has_obstacle) request.obstacle = sc.obstacles[0].center;
  OpenedPlant opened;
  if (!OpenPlant(request, sc.robot, &opened, error, usage)) return false;
  emulator_ = std::move(opened.emulator);
  device_ = opened.device;
  std::unique_ptr<Plant> inner = std::move(opened.plant);
  auto injector = std::make_unique<InjectingPlant>(std::move(inner), options.plant);
  injector_ = injector.get();
  plant_ = std::move(injector);
  return true;
}

std::unique_ptr<Plant> PlantSession::TakePlant() { return std::move(plant_); }

Vec3 PlantSession::TrueTip(const Simulation& sim) const {
  if (emulator_) return emulator_->arm().Sample().tip;  // the physical truth
  return sim.reading().tip;
}

bool PlantSession::PreparePlannerThread() const {
  if (!realtime()) return false;
  devices::TightenTimerSlack();
  return devices::RaiseThreadPriority(devices::kPlannerThreadPriority);
}

void PlantSession::BeforeStep(Simulation& sim) {
  const double t = sim.time();
  if (!offset_known_) {
    plant_offset_ = sim.plant().clock_s() - t;
    offset_known_ = true;
  }
  for (Injection& inj : injections_) {
    if (!inj.active && !inj.done && t >= inj.at_s) {
      inj.active = true;
      inj.injected_at_s = t;
      if (inj.device) emulator_->SetFault(inj.fault, true);
      if (inj.planner == PlannerFault::kNan) injector_->SetNan(true);
      if (inj.planner == PlannerFault::kStall) injector_->Stall(inj.duration_s);
    } else if (inj.active && t >= inj.at_s + inj.duration_s) {
      inj.active = false;
      inj.done = true;
      if (inj.device) emulator_->SetFault(inj.fault, false);
      if (inj.planner == PlannerFault::kNan) injector_->SetNan(false);
    }
  }
  // The operator re-arms once every fault has been gone for rearm_after seconds.
  if (options_.rearm_after > 0 && sim.holding()) {
    double last_clear = -1;
    bool any_active = false;
    for (const Injection& inj : injections_) {
      any_active = any_active || inj.active;
      if (inj.done) last_clear = std::max(last_clear, inj.at_s + inj.duration_s);
    }
    if (!any_active && t >= last_clear + options_.rearm_after) rearm_.Request(&sim);
  }
  // A refused re-arm is asked again next cycle while the conditions hold.
  if (rearm_.pending() && rearm_.Poll(&sim) == Rearm::State::kDone) {
    hold_reached_at_ = -1;
    ++rearms_;
  }
}

void PlantSession::AfterStep(Simulation& sim) {
  const double t = sim.time();
  if (device_) {
    const size_t count = device_->event_count();
    const int reached = device_->holds_reached();
    if (count != device_event_count_ || reached != device_holds_reached_) {
      device_events_ = device_->events();
      device_event_count_ = count;
      device_holds_reached_ = reached;
    }
  }
  // Detection and HOLD times of each injected fault.
  for (Injection& inj : injections_) {
    if (inj.injected_at_s < 0 || inj.detected_at_s >= 0) continue;
    const double injected_plant = inj.injected_at_s + plant_offset_;
    for (const auto& e : device_events_) {
      if (e.detected_at_s + 1e-3 < injected_plant) continue;
      inj.detected_at_s = e.detected_at_s - plant_offset_;
      if (e.last_good_s >= 0) inj.last_good_s = e.last_good_s - plant_offset_;
      inj.detected_as = PlantFaultName(e.fault);
      inj.detail = e.detail;
      break;
    }
    if (inj.detected_at_s < 0) {
      for (const LoggedEvent& f : sim.faults()) {
        if (f.time_s + 1e-9 < inj.injected_at_s) continue;
        inj.detected_at_s = f.time_s;
        inj.detected_as = f.name();
        inj.detail = f.detail;
        break;
      }
    }
  }
  // Faults the run met without an injection (a real device): the device's own detection time
  // of the event that caused the HOLD, else the time the run saw it.
  while (seen_faults_.size() < sim.faults().size()) {
    const LoggedEvent& f = sim.faults()[seen_faults_.size()];
    SeenFault seen{f.time_s, -1, f.name(), f.detail};
    for (const auto& e : device_events_) {
      const double at = e.detected_at_s - plant_offset_;
      if (e.caused_hold && at <= f.time_s + 1e-3) {
        seen.detected_at_s = at;
        seen.detected_as = PlantFaultName(e.fault);
        seen.detail = e.detail;
        seen.last_good_s = e.last_good_s >= 0 ? e.last_good_s - plant_offset_ : -1;
      }
    }
    seen_faults_.push_back(seen);
  }
  // HOLD reached: the plant's own ramp (device plants) or the commanded velocity at zero.
  if (sim.holding()) {
    double hold_at = -1;
    if (device_) {
      // The current HOLD is the last event that caused one.
      for (const auto& e : device_events_) {
        if (e.caused_hold) hold_at = e.hold_at_s >= 0 ? e.hold_at_s - plant_offset_ : -1;
      }
      if (!device_->held()) hold_at = -1;
    } else if (sim.commanded_qdot().isZero(0.0)) {
      hold_at = t;
    }
    if (hold_at >= 0) {
      if (hold_reached_at_ < 0) {
        hold_reached_at_ = hold_at;
        hold_tip_ = TrueTip(sim);
      }
      motion_after_hold_ = std::max(motion_after_hold_, (TrueTip(sim) - hold_tip_).norm());
      for (Injection& inj : injections_) {
        if (inj.detected_at_s >= 0 && inj.hold_at_s < 0) {
          inj.hold_at_s = std::max(hold_at, inj.detected_at_s);
        }
      }
      for (SeenFault& f : seen_faults_) {
        if (f.hold_at_s < 0) f.hold_at_s = std::max(hold_at, f.detected_at_s);
      }
    }
  } else {
    hold_reached_at_ = -1;
  }
  sim.plant().link_stats(&last_stats_);
}

void PlantSession::Close() {
  // The Simulation stops the plant; the emulators go last.
  if (emulator_) emulator_->Stop();
}

void PlantSession::WriteFaults(JsonWriter& w, const Simulation& sim) const {
  w.Key("faults").BeginArray();
  for (const Injection& inj : injections_) {
    w.BeginObject().Field("name", inj.name).Field("injected_at_s", inj.injected_at_s);
    w.Key("detected_at_s");
    inj.detected_at_s >= 0 ? w.Value(inj.detected_at_s) : w.Null();
    w.Key("hold_at_s");
    inj.hold_at_s >= 0 ? w.Value(inj.hold_at_s) : w.Null();
    w.Key("detection_ms");
    inj.detected_at_s >= 0 ? w.Value(1000 * (inj.detected_at_s - inj.injected_at_s)) : w.Null();
    // From the onset to zero velocity at every drive (docs/DEVICES.md, Fault table): from the
    // injection, or from the last good frame when that came later.
    const double onset = std::max(inj.injected_at_s, inj.last_good_s);
    w.Key("last_good_s");
    inj.last_good_s >= 0 ? w.Value(inj.last_good_s) : w.Null();
    w.Key("zero_velocity_ms");
    inj.hold_at_s >= 0 && inj.injected_at_s >= 0 ? w.Value(1000 * (inj.hold_at_s - onset))
                                                 : w.Null();
    w.Field("detected_as", inj.detected_as).Field("detail", inj.detail);
    w.EndObject();
  }
  // Faults nobody injected (a real device, or a planner NaN of its own), as whole as the
  // injected ones: detection by the device, HOLD when the velocities reached zero.
  for (size_t i = 0; i < sim.faults().size(); ++i) {
    const LoggedEvent& f = sim.faults()[i];
    bool injected = false;
    for (const Injection& inj : injections_) {
      injected = injected || (inj.injected_at_s >= 0 && f.time_s + 1e-9 >= inj.injected_at_s &&
                              f.time_s <= inj.at_s + inj.duration_s + 1.0);
    }
    if (injected) continue;
    const SeenFault seen =
        i < seen_faults_.size() ? seen_faults_[i] : SeenFault{f.time_s, -1, "", ""};
    w.BeginObject().Field("name", f.name()).Key("injected_at_s").Null();
    w.Field("detected_at_s", seen.detected_at_s).Key("hold_at_s");
    seen.hold_at_s >= 0 ? w.Value(seen.hold_at_s) : w.Null();
    // Nobody knows the onset of a fault nobody injected: from the last good frame of an
    // absence, else from its detection.
    const double onset = seen.last_good_s >= 0 ? seen.last_good_s : seen.detected_at_s;
    w.Key("last_good_s");
    seen.last_good_s >= 0 ? w.Value(seen.last_good_s) : w.Null();
    w.Key("zero_velocity_ms");
    seen.hold_at_s >= 0 ? w.Value(1000 * (seen.hold_at_s - onset)) : w.Null();
    w.Field("detected_as", seen.detected_as.empty() ? std::string(f.name()) : seen.detected_as);
    w.Field("detail", seen.detail.empty() ? f.detail : seen.detail).EndObject();
  }
  w.EndArray();
}

void PlantSession::WriteFields(JsonWriter& w) const {
  w.Key("link");
  if (device_) {
    w.BeginObject();
    WriteLinkStatsFields(w, last_stats_);
    if (emulator_) w.Field("tracker_device", emulator_->tracker_path());
    if (emulator_) w.Field("motors_device", emulator_->motors_path());
    w.EndObject();
  } else {
    w.Null();
  }
  w.Field("motion_after_hold_m", motion_after_hold_);
}

}  // namespace tendril::app
