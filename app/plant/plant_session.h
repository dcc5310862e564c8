// `tendril run --plant sim|emulator|prototype`: builds the plant a run drives, owns the device
// emulators for `emulator`, injects `--fault NAME@T[+D]` at their times, re-arms like an
// operator when asked, and reports the link and the faults (detection and HOLD times, motion
// after HOLD) for the JSON summary.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/plant/plant_factory.h"
#include "app/plant/rearm.h"
#include "core/base/json_writer.h"
#include "core/loop/simulation.h"
#include "devices/emulator/prototype_emulator.h"
#include "devices/prototype_plant.h"

namespace tendril::app {

struct PlantSessionOptions {
  std::string plant = "sim";        // sim | emulator | prototype
  std::string tracker;              // prototype: the Aurora's serial device
  std::string motors;               // prototype: the EPOS4 line's serial device
  std::vector<std::string> faults;  // NAME@T or NAME@T+D (D: how long it lasts, default 0.5 s)
  double rearm_after = 0;           // re-arm this long after the last fault cleared; 0: never
};

// Names accepted by --fault.
std::vector<std::string> FaultNames();

class PlantSession {
 public:
  PlantSession();
  ~PlantSession();
  // Validates the options against the scenario and, for `emulator`, starts the emulators.
  // False with *error; *usage tells whether it is bad input (exit 2) or a runtime fault (3).
  bool Open(const PlantSessionOptions& options, const Scenario& scenario, std::string* error,
            bool* usage);
  // The plant for Simulation (null: let Simulation build its simulated plant).
  std::unique_ptr<Plant> TakePlant();
  // Device plants run in real time: the caller paces cycles at the scenario's dt.
  bool realtime() const { return kind_ != Kind::kSim; }
  // For the thread that plans on a device plant, once: 1 us timer slack and SCHED_FIFO at
  // devices::kPlannerThreadPriority (best effort; false when refused). Nothing for `sim`.
  bool PreparePlannerThread() const;
  void BeforeStep(Simulation& sim);
  void AfterStep(Simulation& sim);
  void Close();

  // Summary parts: the `faults` array, then `link` and `motion_after_hold_m`.
  void WriteFaults(JsonWriter& w, const Simulation& sim) const;
  void WriteFields(JsonWriter& w) const;
  // The device plant (owned by the Simulation once taken), or null for `sim`.
  const devices::PrototypePlant* device() const { return device_; }
  // Operator re-arms played by --rearm-after that succeeded.
  int rearms() const { return rearms_; }

 private:
  enum class Kind { kSim, kEmulator, kPrototype };
  struct Injection;
  class InjectingPlant;

  Vec3 TrueTip(const Simulation& sim) const;

  Kind kind_ = Kind::kSim;
  PlantSessionOptions options_;
  std::unique_ptr<emulator::PrototypeEmulator> emulator_;
  std::unique_ptr<Plant> plant_;
  InjectingPlant* injector_ = nullptr;         // owned by the Simulation once taken
  devices::PrototypePlant* device_ = nullptr;  // idem
  std::vector<Injection> injections_;
  double plant_offset_ = 0;  // plant clock - run time
  bool offset_known_ = false;
  // HOLD bookkeeping for motion_after_hold_m.
  double hold_reached_at_ = -1;
  Vec3 hold_tip_ = Vec3::Zero();
  double motion_after_hold_ = 0;
  LinkStats last_stats_;
  int rearms_ = 0;
  Rearm rearm_;  // --rearm-after's operator, while the plant works on it
  // The device plant's events, copied when their count or HOLD times change (not every cycle).
  std::vector<devices::PlantEvent> device_events_;
  size_t device_event_count_ = 0;
  int device_holds_reached_ = 0;
  // Detection and HOLD times (run clock) of each entry of sim.faults() nobody injected.
  struct SeenFault {
    double detected_at_s = -1, hold_at_s = -1;
    std::string detected_as, detail;
    double last_good_s = -1;  // an absence's last good frame (-1: not an absence)
  };
  std::vector<SeenFault> seen_faults_;
};

}  // namespace tendril::app
