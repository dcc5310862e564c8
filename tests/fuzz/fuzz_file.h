// libFuzzer helpers: the readers under test take a path, so each input is written to a file in
// a folder of this process's own (mkdtemp under $TMPDIR, else /tmp), named with the extension
// the reader dispatches on.
#pragma once

#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace tendril::fuzz {

// Writes `size` bytes to `<dir>/input<ext>` and returns the path ("" if it could not).
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& ext) {
  static const std::string dir = [] {
    const char* env = std::getenv("TMPDIR");
    std::string tmpl = std::string(env && *env ? env : "/tmp") + "/tendril-fuzz-XXXXXX";
    return ::mkdtemp(tmpl.data()) ? tmpl : std::string();
  }();
  if (dir.empty()) return "";
  const std::string path = dir + "/input" + ext;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return "";
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok ? path : "";
}

}  // namespace tendril::fuzz
