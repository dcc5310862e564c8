// Errors in input files, reported as "file:line: what is wrong" (docs/CONVENTIONS.md, Scenario and
// robot files).
#pragma once

#include <stdexcept>
#include <string>

namespace tendril {

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace tendril
