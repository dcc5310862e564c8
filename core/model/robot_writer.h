// Writes a RobotModel as a robot file that LoadRobotModel reads back to the same model
// (docs/CONVENTIONS.md, Scenario and robot files; docs/CALIBRATION.md, The written robot file).
#pragma once

#include <ostream>
#include <string>

#include "core/model/robot_model.h"

namespace tendril {

// Every block, numbers to 17 significant digits. `trailer` (YAML text, e.g. a `calibration`
// block) is appended as it is.
void WriteRobotModel(const RobotModel& model, std::ostream& out, const std::string& trailer = "");

}  // namespace tendril
