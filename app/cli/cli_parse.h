// Parsing of the small value lists that subcommands take ("v,v,v", "WxH").
#pragma once

#include <string>
#include <vector>

#include "core/model/robot_model.h"

namespace tendril::app {

// "a,b,c" -> finite doubles; false with *error naming `what` and the bad entry.
bool ParseDoubles(const std::string& what, const std::string& text, std::vector<double>* values,
                  std::string* error);
// Actuator column names "C1,...,Cn" for `model`'s tendons (3 per segment, segment 1 first);
// false with *error when the count is not 3N.
bool ParseTendonColumns(const RobotModel& model, const std::string& text,
                        std::vector<std::string>* names, std::string* error);
// "WxH" -> positive sizes up to 16384.
bool ParseSize(const std::string& text, int* width, int* height, std::string* error);
// Actuator vector of `model` (3N+6 entries, positive tendon lengths); empty text: neutral q.
bool ParseActuators(const RobotModel& model, const std::string& text, VecQ* q, std::string* error);

}  // namespace tendril::app
