#include "app/worker/worker_plant.h"

namespace tendril::app {

std::string WorkerPlant::Switch(Simulation* sim, const WorkerCommand& cmd) {
  const std::string& to = *cmd.plant;
  PlantRequest request;
  if (!ParsePlantKind(to, &request.kind)) return "refused: unknown plant '" + to + "'";
  request.tracker = cmd.plant_tracker;
  request.motors = cmd.plant_motors;
  request.start_q = sim->reading().q;
  request.has_obstacle = !sim->obstacles().empty();
  if (request.has_obstacle) request.obstacle = sim->obstacles()[0].center;
  OpenedPlant opened;
  std::string error;
  bool usage = false;
  if (!OpenPlant(request, sim->robot(), &opened, &error, &usage)) {
    return usage ? "refused: " + error : error;
  }
  if (!sim->SwitchPlant(std::move(opened.plant), &error)) {
    return error;  // the old plant (and emulator) keep running; the new emulator stops here
  }
  emulator_ = std::move(opened.emulator);  // the old emulator, if any, stops here
  devices_ = opened.devices;
  return "switched to " + to + (devices_.empty() ? "" : " (" + devices_ + ")") + "; re-arm to move";
}

void WorkerPlant::Close() {
  emulator_.reset();
  devices_.clear();
}

}  // namespace tendril::app
