// `--set KEY=VALUE` on the command line: settings put into a scenario file's YAML before it is
// read, so they are validated exactly as the file's own keys (docs/USER_GUIDE.md, Quick sweeps).
#pragma once

#include <string>
#include <vector>

#include "core/base/yaml_reader.h"
#include "core/world/scenario.h"

namespace tendril {

// Puts every "KEY=VALUE" of `sets` into `root`, in order (a later one wins). KEY is a dotted
// path of map keys (`planner.sigma`, `planner.slowdown.clearance`), a number in it picks an
// entry of a list, 1-based (`obstacles.2.radius`); VALUE is YAML (`0.004`, `[0.1, 0, 0.3]`,
// `surface`). Every node put in is registered with `reader`, so an error about it names the
// --set instead of a file line. Throws ConfigError "--set TEXT: what is wrong" on a malformed
// setting.
void ApplyOverrides(const std::vector<std::string>& sets, YAML::Node root, YamlReader* reader);

// LoadScenario with `sets` applied to the file's YAML first.
Scenario LoadScenario(const std::string& name_or_path, const std::vector<std::string>& sets);

}  // namespace tendril
