// The worker's plant handling (docs/ARCHITECTURE.md, Threads): switching the plant a
// Simulation drives, between cycles and only at rest, through the plant factory
// (app/plant/plant_factory.h), and owning the device emulators while the plant is "emulator".
// The operator's re-arm is app/plant/rearm.h. Worker thread only.
#pragma once

#include <memory>
#include <string>

#include "app/plant/plant_factory.h"
#include "app/worker/worker_types.h"

namespace tendril::app {

class WorkerPlant {
 public:
  // Switches `sim` to the plant `cmd.plant` names, starting from the arm's current state.
  // Returns the "plant" event's detail (what happened, or why it was refused; the old plant
  // keeps running then).
  std::string Switch(Simulation* sim, const WorkerCommand& cmd);
  // The simulation that drove the devices is gone (a restart runs on the simulated plant):
  // the emulators stop.
  void Close();
  const std::string& devices() const { return devices_; }  // "" for the simulator

 private:
  std::unique_ptr<emulator::PrototypeEmulator> emulator_;  // while the plant is "emulator"
  std::string devices_;
};

}  // namespace tendril::app
