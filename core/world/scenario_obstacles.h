// The `obstacles` list of a scenario file (docs/CONVENTIONS.md, Scenario and robot files): one
// entry per obstacle of any kind, read and written back.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/base/yaml_reader.h"
#include "core/world/obstacle.h"

namespace tendril {

// The most points a point set of a scenario may have unless its `capacity` says otherwise.
inline constexpr int kDefaultPointCapacity = 100000;

// The obstacles of `root`, as of t = 0; files are relative to the scenario file r.file().
// Throws ConfigError "file:line: what is wrong".
std::vector<WorldObstacle> ParseObstacles(const YamlReader& r, const YAML::Node& root);
// One obstacle as a YAML flow map (a list entry of `obstacles`), read back by ParseObstacles.
void WriteObstacle(std::ostream& os, const WorldObstacle& o);

}  // namespace tendril
