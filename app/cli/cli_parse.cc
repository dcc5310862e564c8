#include "app/cli/cli_parse.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "app/cli/commands.h"

namespace tendril::app {

void AddSetOption(CLI::App* cmd, std::vector<std::string>* sets) {
  cmd->add_option("--set", *sets,
                  "KEY=VALUE: a scenario key over the file's, e.g. --set planner.sigma=0.004 "
                  "--set sim.duration=5 (repeatable; validated as in the file)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("KEY=VALUE");
}

bool ParseDoubles(const std::string& what, const std::string& text, std::vector<double>* values,
                  std::string* error) {
  values->clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v)) {
      *error = what + ": entry " + std::to_string(values->size() + 1) + " '" + item +
               "' is not a finite number";
      return false;
    }
    values->push_back(v);
  }
  return true;
}

bool ParseTendonColumns(const RobotModel& model, const std::string& text,
                        std::vector<std::string>* names, std::string* error) {
  names->clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) names->push_back(item);
  }
  const size_t n = 3 * static_cast<size_t>(model.num_segments());
  if (names->size() != n) {
    *error = "--columns: " + std::to_string(names->size()) + " names for " + std::to_string(n) +
             " tendons (3 per segment, segment 1 first)";
    return false;
  }
  return true;
}

bool ParseSize(const std::string& text, int* width, int* height, std::string* error) {
  const size_t x = text.find('x');
  char* end = nullptr;
  const long w = x == std::string::npos ? 0 : std::strtol(text.c_str(), &end, 10);
  const bool w_ok = x != std::string::npos && end == text.c_str() + x;
  const long h = w_ok ? std::strtol(text.c_str() + x + 1, &end, 10) : 0;
  if (!w_ok || *end != '\0' || w < 1 || h < 1 || w > 16384 || h > 16384) {
    *error = "--size: '" + text + "' is not WIDTHxHEIGHT (e.g. 1280x720, at most 16384)";
    return false;
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return true;
}

bool ParseActuators(const RobotModel& model, const std::string& text, VecQ* q, std::string* error) {
  *q = model.NeutralQ();
  if (text.empty()) return true;
  std::vector<double> values;
  if (!ParseDoubles("--q", text, &values, error)) return false;
  if (static_cast<int>(values.size()) != model.dof()) {
    *error = "--q: robot '" + model.name + "' has " + std::to_string(model.dof()) +
             " actuators (x, y, z, roll, pitch, yaw, then 3 tendon lengths per segment), got " +
             std::to_string(values.size());
    return false;
  }
  for (int i = 0; i < model.dof(); ++i) (*q)[i] = values[i];
  for (int s = 0; s < model.num_segments(); ++s) {
    for (int j = 0; j < 3; ++j) {
      if (!((*q)[TendonIndex(s, j)] > 0)) {
        *error =
            "--q: tendon length l" + std::to_string(s + 1) + std::to_string(j + 1) + " must be > 0";
        return false;
      }
    }
  }
  return true;
}

}  // namespace tendril::app
