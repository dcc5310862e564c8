// Runs the `tendril` binary under test as a user would, for the CLI test suites.
#pragma once

#include <stdlib.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace tendril::cli_testing {

struct Result {
  int code;         // exit code
  std::string out;  // stdout with stderr folded in
};

// `env_prefix` goes before the binary (e.g. "env -u DISPLAY ").
inline Result RunTendril(const std::string& args, const std::string& env_prefix = "") {
  const std::string cmd = env_prefix + TENDRIL_BINARY + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  if (!p) return {-1, "popen failed: " + cmd};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

// A new folder of its own under $TMPDIR (or /tmp): TMPDIR/<prefix>-XXXXXX.
inline std::string MakeTempDir(const std::string& prefix) {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/" + prefix + "-XXXXXX";
  return mkdtemp(tmpl.data());
}

}  // namespace tendril::cli_testing
