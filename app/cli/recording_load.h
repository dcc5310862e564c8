// A recording and the scenario of each of its parts, loaded for a subcommand (replay, plot),
// with its errors and warnings printed as "tendril CMD: ...".
#pragma once

#include <string>
#include <vector>

#include "core/record/recording.h"
#include "core/world/scenario.h"

namespace tendril::app {

// Loads `file` and the scenario of each of its parts (rec->scenarios[p] -> (*scenarios)[p]),
// so that every cycle is shown with its own robot and obstacle meshes.
bool LoadRecordingForCommand(const std::string& cmd, const std::string& file, Recording* rec,
                             std::vector<Scenario>* scenarios);

}  // namespace tendril::app
