#include "app/interface/command_parser.h"

#include <cmath>
#include <exception>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/base/config_error.h"
#include "core/base/yaml_reader.h"
#include "core/world/scenario_obstacles.h"

namespace tendril::app {
namespace {

using nlohmann::json;

// Thrown inside the parser only; ParseCommand turns it into the error text.
struct Invalid {
  std::string message;
};

[[noreturn]] void Fail(const std::string& message) { throw Invalid{message}; }

void CheckKeys(const json& j, const char* what, std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : allowed) known = known || it.key() == k;
    if (known) continue;
    std::string list;
    for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
    Fail(std::string("unknown key '") + it.key() + "' in " + what + " (known: " + list + ")");
  }
}

double Number(const json& v, const std::string& where) {
  if (!v.is_number()) Fail("'" + where + "': expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail("'" + where + "': not a finite number");
  return d;
}

Vec3 Vector(const json& j, const char* key, double bound, const char* unit) {
  if (!j.contains(key)) Fail(std::string("missing '") + key + "'");
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != 3) Fail(std::string("'") + key + "': expected [x, y, z]");
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
    out[i] = Number(v[i], where);
    if (std::abs(out[i]) > bound) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "' = %g: must be within +-%g %s", out[i], bound, unit);
      Fail("'" + where + buf);
    }
  }
  return out;
}

int Integer(const json& j, const char* key, int lo, int hi) {
  const json& v = j.at(key);
  if (!v.is_number_integer()) Fail(std::string("'") + key + "': expected an integer");
  const long long n = v.get<long long>();
  if (n < lo || n > hi) {
    Fail(std::string("'") + key + "' = " + std::to_string(n) + ": must be in " +
         std::to_string(lo) + ".." + std::to_string(hi));
  }
  return static_cast<int>(n);
}

// A list index shifts when an earlier obstacle is deleted: obstacles are addressed by what
// stays (docs/INTERFACE.md, Addressing obstacles). Checked before the unknown keys, so that the
// answer says what to use instead.
void RefuseIndex(const json& j, const char* what) {
  if (!j.contains("index")) return;
  Fail(std::string("'index' is not accepted in ") + what +
       " (an index shifts when an earlier obstacle is deleted): give the obstacle's "
       "'obstacle_id' or 'name'");
}

ObstacleRef Ref(const json& j) {
  ObstacleRef ref;
  const int given = (j.contains("obstacle_id") ? 1 : 0) + (j.contains("name") ? 1 : 0);
  if (given != 1) Fail("give the obstacle's 'obstacle_id' or 'name' (one of them)");
  if (j.contains("obstacle_id")) {
    ref.id = Integer(j, "obstacle_id", 0, 1 << 30);
  } else {
    const json& n = j.at("name");
    if (!n.is_string() || n.get<std::string>().empty()) Fail("'name': expected a non-empty string");
    ref.name = n.get<std::string>();
  }
  return ref;
}

// add_obstacle: an obstacle as in scenario files (docs/CONVENTIONS.md), inline only: no file
// from the network. JSON is YAML, so the scenario reader checks it with its own messages.
WorldObstacle Obstacle(const json& j) {
  if (!j.contains("obstacle")) Fail("missing 'obstacle'");
  const json& o = j.at("obstacle");
  if (!o.is_object()) Fail("'obstacle': expected an object with scenario keys");
  if (o.contains("mesh")) Fail("'obstacle.mesh': no files from the network (inline kinds only)");
  if (o.contains("points") && !o.at("points").is_array()) {
    Fail("'obstacle.points': a list of [x, y, z] (no files from the network)");
  }
  std::vector<WorldObstacle> list;
  try {
    const std::string text = "obstacles: [" + o.dump() + "]";
    YamlReader reader("request");
    list = ParseObstacles(reader, YamlReader::LoadString(text, "request"));
  } catch (const std::exception& e) {
    Fail(std::string("'obstacle': ") + e.what());
  }
  if (list.size() != 1) Fail("'obstacle': expected one obstacle");
  for (int i = 0; i < 3; ++i) {
    if (std::abs(list[0].center[i]) > kMaxPositionM) Fail("'obstacle': centre out of range");
    if (std::abs(list[0].velocity[i]) > kMaxSpeedMps) Fail("'obstacle': velocity out of range");
  }
  return list[0];
}

const ParamRow* FindRow(const std::string& name) {
  for (const ParamRow& row : PlannerParamTable()) {
    if (name == row.name) return &row;
  }
  return nullptr;
}

std::vector<ParamEdit> Params(const json& j) {
  if (!j.contains("params")) Fail("missing 'params'");
  const json& p = j.at("params");
  if (!p.is_object() || p.empty()) Fail("'params': expected an object {name: value}");
  std::vector<ParamEdit> edits;
  for (auto it = p.begin(); it != p.end(); ++it) {
    const ParamRow* row = FindRow(it.key());
    if (row == nullptr) Fail("unknown parameter '" + it.key() + "' (docs/CONVENTIONS.md)");
    const std::string where = "params." + it.key();
    ParamEdit e{row, 0};
    if (row->kind == ParamKind::kChoice) {
      if (!it.value().is_string()) Fail("'" + where + "': expected one of " + row->ChoiceList());
      PlannerParams scratch;
      if (!row->SetChoice(it.value().get<std::string>(), &scratch)) {
        Fail("'" + where + "': '" + it.value().get<std::string>() + "' is not one of " +
             row->ChoiceList());
      }
      e.value = row->choice->get(scratch);
    } else {
      e.value = Number(it.value(), where);
      if (row->kind == ParamKind::kInteger && e.value != std::floor(e.value)) {
        Fail("'" + where + "': expected an integer");
      }
      if (!row->InRange(e.value)) Fail("'" + where + "': " + row->RangeMessage());
    }
    edits.push_back(e);
  }
  return edits;
}

struct Entry {
  const char* name;
  CommandKind kind;
  std::initializer_list<const char*> keys;  // besides "cmd" and "id"
};

const Entry kCommands[] = {
    {"set_target", CommandKind::kSetTarget, {"cmd", "id", "position"}},
    {"twist", CommandKind::kTwist, {"cmd", "id", "linear", "ttl"}},
    {"move_obstacle",
     CommandKind::kMoveObstacle,
     {"cmd", "id", "obstacle_id", "name", "center", "velocity"}},
    {"add_obstacle", CommandKind::kAddObstacle, {"cmd", "id", "obstacle"}},
    {"remove_obstacle", CommandKind::kRemoveObstacle, {"cmd", "id", "obstacle_id", "name"}},
    {"hold", CommandKind::kHold, {"cmd", "id"}},
    {"rearm", CommandKind::kRearm, {"cmd", "id"}},
    {"pause", CommandKind::kPause, {"cmd", "id"}},
    {"resume", CommandKind::kResume, {"cmd", "id"}},
    {"step", CommandKind::kStep, {"cmd", "id", "n"}},
    {"set_params", CommandKind::kSetParams, {"cmd", "id", "params"}},
    {"load_scenario", CommandKind::kLoadScenario, {"cmd", "id", "name"}},
    {"get_world", CommandKind::kGetWorld, {"cmd", "id"}},
    {"get_state", CommandKind::kGetState, {"cmd", "id"}},
    {"ping", CommandKind::kPing, {"cmd", "id"}},
};

void ParseBody(const json& j, const Entry& e, ParsedCommand* out) {
  if (e.kind == CommandKind::kMoveObstacle || e.kind == CommandKind::kRemoveObstacle) {
    RefuseIndex(j, e.name);
  }
  CheckKeys(j, e.name, e.keys);
  out->kind = e.kind;
  switch (e.kind) {
    case CommandKind::kSetTarget:
      out->position = Vector(j, "position", kMaxPositionM, "m");
      break;
    case CommandKind::kTwist:
      out->linear = Vector(j, "linear", kMaxSpeedMps, "m/s");
      if (j.contains("ttl")) {
        out->ttl = Number(j.at("ttl"), "ttl");
        if (!(out->ttl > 0 && out->ttl <= kMaxTwistTtlS)) Fail("'ttl': must be in (0, 1] s");
      }
      break;
    case CommandKind::kMoveObstacle:
      out->obstacle = Ref(j);
      out->has_center = j.contains("center");
      out->has_velocity = j.contains("velocity");
      if (!out->has_center && !out->has_velocity) Fail("give 'center', 'velocity' or both");
      if (out->has_center) out->center = Vector(j, "center", kMaxPositionM, "m");
      if (out->has_velocity) out->velocity = Vector(j, "velocity", kMaxSpeedMps, "m/s");
      break;
    case CommandKind::kAddObstacle:
      out->added = Obstacle(j);
      break;
    case CommandKind::kRemoveObstacle:
      out->obstacle = Ref(j);
      break;
    case CommandKind::kStep:
      out->steps = j.contains("n") ? Integer(j, "n", 1, kMaxSteps) : 1;
      break;
    case CommandKind::kSetParams:
      out->params = Params(j);
      break;
    case CommandKind::kLoadScenario: {
      if (!j.contains("name") || !j.at("name").is_string()) Fail("'name': expected a string");
      out->scenario = j.at("name").get<std::string>();
      static const std::regex kName("[A-Za-z0-9_-]{1,64}");
      if (!std::regex_match(out->scenario, kName)) {
        Fail(
            "'name': a scenario name from config/scenarios (letters, digits, '_', '-'), not a "
            "path");
      }
      break;
    }
    default:
      break;
  }
}

}  // namespace

const char* CommandName(CommandKind kind) {
  for (const Entry& e : kCommands) {
    if (e.kind == kind) return e.name;
  }
  return "?";
}

bool ParseCommand(std::string_view text, ParsedCommand* out, std::string* error) {
  *out = ParsedCommand();
  if (text.size() > kMaxRequestBytes) {
    *error = "request of " + std::to_string(text.size()) + " bytes is over the limit of " +
             std::to_string(kMaxRequestBytes);
    return false;
  }
  try {
    const json j = json::parse(text.begin(), text.end());
    if (!j.is_object()) Fail("a request is one JSON object with 'cmd'");
    if (j.contains("id")) {
      const json& id = j.at("id");
      if (!id.is_number_integer() && !id.is_string()) Fail("'id': expected an integer or string");
      if (id.is_string() && id.get_ref<const std::string&>().size() > 128) {
        Fail("'id': at most 128 characters");
      }
      out->id = id.dump();
    }
    if (!j.contains("cmd") || !j.at("cmd").is_string()) Fail("missing 'cmd' (a string)");
    const std::string& cmd = j.at("cmd").get_ref<const std::string&>();
    for (const Entry& e : kCommands) {
      if (cmd == e.name) {
        ParseBody(j, e, out);
        return true;
      }
    }
    std::string list;
    for (const Entry& e : kCommands) list += std::string(list.empty() ? "" : ", ") + e.name;
    Fail("unknown command '" + cmd.substr(0, 64) + "' (known: " + list + ")");
  } catch (const Invalid& e) {
    *error = e.message;
  } catch (const json::out_of_range& e) {
    *error = std::string("not a finite number (a number out of the double's range): ") + e.what();
  } catch (const json::exception& e) {
    *error = std::string("malformed JSON: ") + e.what();
  } catch (const std::exception& e) {
    *error = e.what();
  }
  return false;
}

void ApplyParamEdits(const std::vector<ParamEdit>& edits, PlannerParams* params) {
  for (const ParamEdit& e : edits) {
    switch (e.row->kind) {
      case ParamKind::kReal:
        params->*(e.row->real) = e.value;
        break;
      case ParamKind::kInteger:
        params->*(e.row->integer) = static_cast<int>(e.value);
        break;
      case ParamKind::kChoice:
        e.row->choice->set(params, static_cast<int>(e.value));
        break;
    }
  }
}

}  // namespace tendril::app
