#include "app/cli/recording_load.h"

#include <iostream>

#include "core/base/config_error.h"

namespace tendril::app {

// Loads `file` and the scenario of each of its parts (rec->scenarios[p] -> (*scenarios)[p]),
// so that every cycle is shown with its own robot and obstacle meshes.
bool LoadRecordingForCommand(const std::string& cmd, const std::string& file, Recording* rec,
                             std::vector<Scenario>* scenarios) {
  try {
    *rec = LoadRecording(file);
    scenarios->clear();
    for (const RecordedScenario& part : rec->scenarios) {
      try {
        scenarios->push_back(LoadRecordedScenario(part));
      } catch (const ConfigError& e) {
        throw ConfigError(file + ": the scenario from cycle " + std::to_string(part.first_cycle) +
                          " does not load: " + e.what());
      }
    }
  } catch (const ConfigError& e) {
    std::cerr << "tendril " << cmd << ": " << e.what() << "\n";
    return false;
  }
  if (rec->truncated || rec->corrupt_block_at >= 0) {
    std::cerr << "tendril " << cmd << ": warning: " << rec->warning << "\n";
  }
  if (rec->cycles.empty()) {
    std::cerr << "tendril " << cmd << ": " << file << ": the recording holds no cycles\n";
    return false;
  }
  return true;
}

}  // namespace tendril::app
