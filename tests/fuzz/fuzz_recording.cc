// libFuzzer: the recording reader on arbitrary bytes. A foreign, corrupt or short file must end
// in ConfigError ("path: record K at byte B ...") or a truncated recording, never in another
// exception, a crash, a hang or an allocation the file's lengths alone ask for.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/config_error.h"
#include "core/record/recording.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = tendril::fuzz::WriteInput(data, size, ".trec");
  if (path.empty()) return 0;
  try {
    tendril::LoadRecording(path);
  } catch (const tendril::ConfigError&) {
  }
  return 0;
}
