// The one place a plant is built: for `tendril run --plant` (through PlantSession) and for the
// GUI's plant switch (the worker). Sim, the device emulators on pseudo-terminals, or the
// prototype's serial devices (docs/ARCHITECTURE.md, Threads; docs/DEVICES.md, Decisions).
#pragma once

#include <memory>
#include <string>

#include "core/loop/plant.h"
#include "core/model/robot_model.h"
#include "devices/emulator/prototype_emulator.h"
#include "devices/prototype_plant.h"

namespace tendril::app {

enum class PlantKind { kSim, kEmulator, kPrototype };
const char* PlantKindName(PlantKind kind);
// "sim", "emulator" or "prototype"; false for anything else.
bool ParsePlantKind(const std::string& name, PlantKind* kind);

// Drive replies the in-process emulators are allowed [s] (docs/DEVICES.md, Decisions: Reply
// timeout): they share the cores with the planner and the UI.
constexpr double kEmulatorReplyTimeoutFloor = 0.05;

struct PlantRequest {
  PlantKind kind = PlantKind::kSim;
  std::string tracker, motors;  // kPrototype: the Aurora's and the EPOS4 line's serial devices
  VecQ start_q;                 // the state the plant starts from (devices: the home tendons)
  double tracker_noise = 0;     // kSim
  unsigned long long seed = 1;  // kSim (SimulatedPlant's default)
  // kEmulator: the emulated arm's tendons at power-up (encoders read 0 there, and the plant homes
  // from the tracker); zero: straight, whatever the scenario believes.
  Vec3 emulator_arm = Vec3::Zero();
  bool has_obstacle = false;  // kEmulator: where the emulated obstacle coil sits
  Vec3 obstacle = Vec3::Zero();
};

struct OpenedPlant {
  std::unique_ptr<Plant> plant;
  devices::PrototypePlant* device = nullptr;              // `plant` when it is a device plant
  std::unique_ptr<emulator::PrototypeEmulator> emulator;  // running, for kEmulator; goes last
  std::string devices;  // "tracker, motors" for device plants, else empty
};

// The checks OpenPlant makes before building anything: false with *error when `request` cannot
// be met for `robot` (bad usage).
bool CheckPlantRequest(const PlantRequest& request, const RobotModel& robot, std::string* error);

// Builds the plant `request` asks for, for `robot` (not started: Simulation starts it). False
// with *error, and *usage = true when the request itself is wrong (bad usage, exit 2: a
// prototype plant for a robot of more than one segment, no devices given) or false when
// starting the emulators failed (a runtime fault, exit 3).
bool OpenPlant(const PlantRequest& request, const RobotModel& robot, OpenedPlant* out,
               std::string* error, bool* usage);

}  // namespace tendril::app
