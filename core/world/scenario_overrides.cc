#include "core/world/scenario_overrides.h"

#include <cctype>

namespace tendril {
namespace {

bool IsIndex(const std::string& part) {
  if (part.empty() || part.size() > 6) return false;
  for (char c : part) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

std::vector<std::string> SplitKey(const std::string& key, const std::string& label) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) throw ConfigError(label + ": KEY has an empty part (e.g. planner.sigma)");
    parts.push_back(part);
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// The value of `text` as YAML (a scalar, or a flow list or map).
YAML::Node ParseValue(const std::string& text, const std::string& label) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(label + ": malformed VALUE: " + e.msg);
  }
}

void ApplyOne(const std::string& set, YAML::Node root, YamlReader* reader) {
  const std::string label = "--set " + set;
  const size_t eq = set.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(label + ": expected KEY=VALUE, e.g. --set planner.sigma=0.004");
  }
  const std::vector<std::string> parts = SplitKey(set.substr(0, eq), label);
  const YAML::Node value = ParseValue(set.substr(eq + 1), label);
  if (!value.IsDefined() || value.IsNull()) {
    throw ConfigError(label + ": VALUE is empty");
  }
  YAML::Node node = root;
  std::string path;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (node.IsSequence()) {
      if (!IsIndex(part) || std::stoi(part) < 1 || std::stoul(part) > node.size()) {
        throw ConfigError(label + ": '" + path + "' is a list of " + std::to_string(node.size()) +
                          "; '" + part + "' must be an entry's number, 1.." +
                          std::to_string(node.size()));
      }
      const size_t k = std::stoul(part) - 1;
      if (last) {
        node[k] = value;
        reader->AddOrigin(node[k], label);
        return;
      }
      node.reset(node[k]);
    } else {
      if (!node.IsMap()) {
        throw ConfigError(label + ": '" + path + "' is not a mapping of keys, so it has no '" +
                          part + "'");
      }
      YAML::Node child = node[part];
      if (last || !child) {
        // A new key node (or a replaced value) carries the --set's name into errors.
        const YAML::Node key(part);
        const YAML::Node put = last ? value : YAML::Node(YAML::NodeType::Map);
        node.remove(part);
        node.force_insert(key, put);
        reader->AddOrigin(key, label);
        reader->AddOrigin(put, label);
        if (last) return;
        child = node[part];
      }
      node.reset(child);
    }
    path += (path.empty() ? "" : ".") + part;
  }
}

}  // namespace

void ApplyOverrides(const std::vector<std::string>& sets, YAML::Node root, YamlReader* reader) {
  for (const std::string& set : sets) ApplyOne(set, root, reader);
}

}  // namespace tendril
