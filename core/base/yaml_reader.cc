#include "core/base/yaml_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

namespace tendril {

YAML::Node YamlReader::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return LoadString(text.str(), path);
}

YAML::Node YamlReader::LoadString(const std::string& text, const std::string& origin) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) {
      throw ConfigError(origin + ":1: expected a mapping of keys at the top level");
    }
    return root;
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << origin << ":" << (e.mark.line + 1) << ": malformed YAML: " << e.msg;
    throw ConfigError(os.str());
  }
}

void YamlReader::AddOrigin(const YAML::Node& node, std::string label) {
  origins_.push_back({node, std::move(label)});
}

std::string YamlReader::Where(const YAML::Node& node) const {
  for (const Origin& o : origins_) {
    if (o.node.is(node)) return o.label;
  }
  std::ostringstream os;
  int line = node.Mark().line;
  os << file_ << ":" << (line >= 0 ? line + 1 : 1);
  return os.str();
}

void YamlReader::Fail(const YAML::Node& node, const std::string& message) const {
  throw ConfigError(Where(node) + ": " + message);
}

std::string YamlReader::Nearest(const std::string& word,
                                const std::vector<std::string>& candidates) {
  // Levenshtein distance, case-insensitive; a candidate within a third of the word's length
  // (at least 1, at most 3 edits) is a likely typo.
  auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  auto distance = [&lower](const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diag = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t up = row[j];
        row[j] =
            std::min({row[j] + 1, row[j - 1] + 1, diag + (lower(a[i - 1]) != lower(b[j - 1]))});
        diag = up;
      }
    }
    return row[b.size()];
  };
  const size_t limit = std::min<size_t>(3, std::max<size_t>(1, word.size() / 3));
  std::string best;
  size_t best_d = limit + 1;
  for (const std::string& c : candidates) {
    const size_t d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

void YamlReader::CheckKeys(const YAML::Node& map, const std::string& what,
                           const std::vector<std::string>& allowed, const std::string& form) const {
  if (!map.IsMap()) {
    std::string shape = form;
    if (shape.empty()) {
      for (const auto& a : allowed) shape += (shape.empty() ? "{" : ", ") + a + ": ...";
      shape += "}";
    }
    Fail(map, "'" + what + "' must be a mapping, " + shape);
  }
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) Fail(kv.first, "keys in " + what + " must be plain names");
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    const std::string near = Nearest(key, allowed);
    Fail(kv.first, "unknown key '" + key + "' in " + what +
                       (near.empty() ? "" : ": did you mean '" + near + "'?") +
                       " (expected one of: " + list + ")");
  }
}

double YamlReader::AsNumber(const YAML::Node& node, const std::string& what) const {
  if (!node.IsScalar()) Fail(node, "'" + what + "' must be a number");
  double v = 0;
  const std::string text = node.Scalar();
  // yaml-cpp accepts .nan/.inf; reject them explicitly with a clear message.
  if (!YAML::convert<double>::decode(node, v)) {
    Fail(node, "'" + what + "' must be a number, got '" + text + "'");
  }
  if (!std::isfinite(v)) Fail(node, "'" + what + "' must be finite, got '" + text + "'");
  return v;
}

double YamlReader::Number(const YAML::Node& map, const std::string& key) const {
  const YAML::Node n = map[key];
  if (!n) Fail(map, "missing required key '" + key + "'");
  return AsNumber(n, key);
}

double YamlReader::Number(const YAML::Node& map, const std::string& key, double fallback) const {
  const YAML::Node n = map[key];
  return n ? AsNumber(n, key) : fallback;
}

double YamlReader::PositiveNumber(const YAML::Node& map, const std::string& key,
                                  double fallback) const {
  const YAML::Node n = map[key];
  if (!n) return fallback;
  const double v = AsNumber(n, key);
  if (!(v > 0)) Fail(n, "'" + key + "' must be > 0, got " + n.Scalar());
  return v;
}

int YamlReader::Integer(const YAML::Node& map, const std::string& key, int fallback) const {
  const YAML::Node n = map[key];
  if (!n) return fallback;
  int v = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
    Fail(n, "'" + key + "' must be an integer");
  }
  return v;
}

bool YamlReader::Bool(const YAML::Node& map, const std::string& key, bool fallback) const {
  const YAML::Node n = map[key];
  if (!n) return fallback;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    Fail(n, "'" + key + "' must be true or false");
  }
  return v;
}

std::string YamlReader::String(const YAML::Node& map, const std::string& key) const {
  const YAML::Node n = map[key];
  if (!n) Fail(map, "missing required key '" + key + "'");
  if (!n.IsScalar()) Fail(n, "'" + key + "' must be a string");
  return n.Scalar();
}

std::string YamlReader::String(const YAML::Node& map, const std::string& key,
                               const std::string& fallback) const {
  const YAML::Node n = map[key];
  if (!n) return fallback;
  if (!n.IsScalar()) Fail(n, "'" + key + "' must be a string");
  return n.Scalar();
}

std::vector<double> YamlReader::Numbers(const YAML::Node& node, const std::string& what,
                                        size_t n) const {
  if (!node.IsSequence())
    Fail(node, "'" + what + "' must be a list of " + std::to_string(n) + " numbers" +
                   (n == 3   ? ", [x, y, z]"
                    : n == 6 ? ", [x, y, z, roll, pitch, yaw]"
                             : ""));
  if (node.size() != n) {
    Fail(node, "'" + what + "' must have " + std::to_string(n) + " entries, got " +
                   std::to_string(node.size()));
  }
  std::vector<double> out;
  out.reserve(n);
  for (const auto& e : node) out.push_back(AsNumber(e, what));
  return out;
}

std::array<double, 3> YamlReader::Vec3(const YAML::Node& map, const std::string& key) const {
  const YAML::Node n = map[key];
  if (!n) Fail(map, "missing required key '" + key + "'");
  const auto v = Numbers(n, key, 3);
  return {v[0], v[1], v[2]};
}

std::array<double, 3> YamlReader::Vec3(const YAML::Node& map, const std::string& key,
                                       std::array<double, 3> fallback) const {
  return map[key] ? Vec3(map, key) : fallback;
}

}  // namespace tendril
