// libFuzzer: the scenario file reader (every obstacle kind: sphere, box, capsule, cylinder, mesh,
// points, moving or not) on arbitrary text. Bad input must end in ConfigError ("file:line: ..."),
// never in another exception, a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/config_error.h"
#include "core/world/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    tendril::LoadScenarioFromYaml(text, "fuzz.yaml");
  } catch (const tendril::ConfigError&) {
  }
  return 0;
}
