#include "app/plant/plant_factory.h"

#include "core/loop/realistic_plant.h"

namespace tendril::app {

const char* PlantKindName(PlantKind kind) {
  switch (kind) {
    case PlantKind::kSim:
      return "sim";
    case PlantKind::kEmulator:
      return "emulator";
    case PlantKind::kPrototype:
      return "prototype";
  }
  return "?";
}

bool ParsePlantKind(const std::string& name, PlantKind* kind) {
  for (PlantKind k : {PlantKind::kSim, PlantKind::kEmulator, PlantKind::kPrototype}) {
    if (name == PlantKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

bool CheckPlantRequest(const PlantRequest& request, const RobotModel& robot, std::string* error) {
  if (request.kind == PlantKind::kSim) return true;
  if (robot.num_segments() != 1) {
    *error = "robot '" + robot.name + "' has " + std::to_string(robot.num_segments()) +
             " segments; the prototype has 1";
    return false;
  }
  if (request.kind == PlantKind::kPrototype &&
      (request.tracker.empty() || request.motors.empty())) {
    *error = "the prototype needs its tracker and motor devices";
    return false;
  }
  return true;
}

bool OpenPlant(const PlantRequest& request, const RobotModel& robot, OpenedPlant* out,
               std::string* error, bool* usage) {
  *out = OpenedPlant();
  *usage = true;
  if (request.kind == PlantKind::kSim) {
    // The robot file's plant: ideal, or one that is not the model (`plant_model`).
    out->plant = MakeModelPlant(robot, request.start_q, request.tracker_noise, request.seed);
    *usage = false;
    return true;
  }
  if (!CheckPlantRequest(request, robot, error)) return false;
  *usage = false;
  devices::PrototypePlantOptions po;
  po.drives.home_lengths = request.start_q.segment<3>(TendonIndex(0, 0));
  if (request.kind == PlantKind::kEmulator) {
    emulator::PrototypeEmulatorOptions eo;
    eo.initial_tendons = request.emulator_arm;
    if (request.has_obstacle) eo.obstacle = request.obstacle;
    auto emu = std::make_unique<emulator::PrototypeEmulator>(robot, eo);
    if (!emu->Start(error)) {
      *error = "the device emulators failed to start: " + *error;
      return false;
    }
    po.tracker_path = emu->tracker_path();
    po.motors_path = emu->motors_path();
    po.reply_timeout_floor = kEmulatorReplyTimeoutFloor;
    out->emulator = std::move(emu);
  } else {
    po.tracker_path = request.tracker;
    po.motors_path = request.motors;
  }
  out->devices = po.tracker_path + ", " + po.motors_path;
  auto device = std::make_unique<devices::PrototypePlant>(robot, po);
  out->device = device.get();
  out->plant = std::move(device);
  return true;
}

}  // namespace tendril::app
