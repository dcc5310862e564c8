// Validating access to YAML nodes: every failure names the file, line and key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <string>
#include <vector>

#include "core/base/config_error.h"

namespace tendril {

class YamlReader {
 public:
  // Parses `path`; throws ConfigError("path:line: ...") on malformed YAML or missing file.
  static YAML::Node LoadFile(const std::string& path);
  // Parses `text` as if it were a file named `origin` (errors read "origin:line: ...").
  static YAML::Node LoadString(const std::string& text, const std::string& origin);

  explicit YamlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  // "file:line: message" for the node's position (line is 1-based).
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const;
  std::string Where(const YAML::Node& node) const;

  // Errors at `node` (a value or key put in by --set) name `label` instead of file:line.
  void AddOrigin(const YAML::Node& node, std::string label);

  // Rejects keys of `map` that are not in `allowed` (naming the nearest allowed key), and
  // non-map nodes (showing the expected form, `form` or one built from `allowed`).
  void CheckKeys(const YAML::Node& map, const std::string& what,
                 const std::vector<std::string>& allowed, const std::string& form = "") const;
  // The entry of `candidates` nearest to `word` by edit distance, if it is a likely typo of it.
  static std::string Nearest(const std::string& word, const std::vector<std::string>& candidates);

  // Required / optional scalars. Numbers must be finite; `key` is reported in errors.
  double Number(const YAML::Node& map, const std::string& key) const;
  double Number(const YAML::Node& map, const std::string& key, double fallback) const;
  double PositiveNumber(const YAML::Node& map, const std::string& key, double fallback) const;
  int Integer(const YAML::Node& map, const std::string& key, int fallback) const;
  bool Bool(const YAML::Node& map, const std::string& key, bool fallback) const;
  std::string String(const YAML::Node& map, const std::string& key) const;
  std::string String(const YAML::Node& map, const std::string& key,
                     const std::string& fallback) const;
  // A finite number from a scalar node.
  double AsNumber(const YAML::Node& node, const std::string& what) const;
  // A sequence of exactly `n` finite numbers.
  std::vector<double> Numbers(const YAML::Node& node, const std::string& what, size_t n) const;
  std::array<double, 3> Vec3(const YAML::Node& map, const std::string& key) const;
  std::array<double, 3> Vec3(const YAML::Node& map, const std::string& key,
                             std::array<double, 3> fallback) const;

 private:
  struct Origin {
    YAML::Node node;
    std::string label;
  };
  std::string file_;
  std::vector<Origin> origins_;
};

}  // namespace tendril
