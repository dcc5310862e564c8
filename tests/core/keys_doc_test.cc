// docs/KEYS.md names every key of every map of robot and scenario files: each map's allowed keys
// are read from the loader's own error for an unknown key ("expected one of: ..."), so a key
// added to a loader without its line in the reference fails here.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>
#include <sstream>

#include "core/base/config_error.h"
#include "core/model/robot_model.h"
#include "core/planner/param_table.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

std::string Reference() {
  std::ifstream in(std::string(TENDRIL_SOURCE_DIR) + "/docs/KEYS.md");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The keys a map allows, from the error for the unknown key `zzzz` put into it.
std::vector<std::string> AllowedKeys(const std::string& error) {
  const std::string mark = "expected one of: ";
  const size_t at = error.find(mark);
  EXPECT_NE(at, std::string::npos) << error;
  if (at == std::string::npos) return {};
  std::vector<std::string> keys;
  std::istringstream list(error.substr(at + mark.size(), error.rfind(')') - at - mark.size()));
  for (std::string k; std::getline(list, k, ',');)
    keys.push_back(k.substr(k.find_first_not_of(' ')));
  return keys;
}

std::string TempFile(const std::string& name, const std::string& body) {
  static std::string dir;
  if (dir.empty()) {
    std::string tmpl = std::string(getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp") + "/keysXXXXXX";
    dir = mkdtemp(tmpl.data());
  }
  std::ofstream(dir + "/" + name) << body;
  return dir + "/" + name;
}

std::string ScenarioError(const std::string& body) {
  try {
    LoadScenario(TempFile("s.yaml", body));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "loaded";
}

std::string RobotError(const std::string& body) {
  try {
    LoadRobotModel(TempFile("r.yaml", body));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "loaded";
}

void ExpectDocumented(const std::string& map, const std::vector<std::string>& keys) {
  static const std::string doc = Reference();
  ASSERT_FALSE(doc.empty()) << "docs/KEYS.md not found";
  EXPECT_FALSE(keys.empty()) << map;
  for (const std::string& k : keys) {
    EXPECT_NE(doc.find("`" + k + "`"), std::string::npos) << map << ": `" << k << "`";
  }
}

TEST(KeysDoc, EveryScenarioKeyIsInTheReference) {
  const std::string head = "name: t\nrobot: paper-sim\ntarget: {position: [0, 0, 0.3]}\n";
  ExpectDocumented("scenario", AllowedKeys(ScenarioError(head + "zzzz: 1\n")));
  ExpectDocumented("sim", AllowedKeys(ScenarioError(head + "sim: {zzzz: 1}\n")));
  ExpectDocumented("initial", AllowedKeys(ScenarioError(head + "initial: {zzzz: 1}\n")));
  ExpectDocumented("target", AllowedKeys(ScenarioError(
                                 "name: t\nrobot: paper-sim\ntarget: {position: [0, 0, 0.3], "
                                 "zzzz: 1}\n")));
  for (const char* o : {"{center: [0, 0, 0], zzzz: 1}", "{box: {size: [1, 1, 1]}, zzzz: 1}",
                        "{box: {zzzz: 1}}", "{capsule: {zzzz: 1}}",
                        "{capsule: {a: [0, 0, 0], "
                        "b: [0, 0, 1]}, zzzz: 1}",
                        "{points: [], zzzz: 1}", "{mesh: x.obj, zzzz: 1}"}) {
    ExpectDocumented(o, AllowedKeys(ScenarioError(head + "obstacles:\n  - " + o + "\n")));
  }
  ExpectDocumented("script", AllowedKeys(ScenarioError(head + "script: {zzzz: 1}\n")));
  // The planner section and its maps: every row of the planner table.
  ExpectDocumented("planner", AllowedKeys(ScenarioError(head + "planner: {zzzz: 1}\n")));
  for (const ParamRow& row : PlannerParamTable()) ExpectDocumented("planner row", {row.key});
}

TEST(KeysDoc, EveryRobotKeyIsInTheReference) {
  const std::string head = "name: r\nsegments:\n  - {length: 0.1}\n";
  ExpectDocumented("robot", AllowedKeys(RobotError(head + "zzzz: 1\n")));
  ExpectDocumented("segment", AllowedKeys(RobotError("name: r\nsegments:\n  - {zzzz: 1}\n")));
  for (const char* m : {"base", "limits", "drives", "tracker", "plant_model", "estimation"}) {
    ExpectDocumented(m, AllowedKeys(RobotError(head + m + ": {zzzz: 1}\n")));
  }
  ExpectDocumented("to_base", AllowedKeys(RobotError(head + "tracker: {to_base: {zzzz: 1}}\n")));
  ExpectDocumented("routing", AllowedKeys(RobotError(head + "routing: [{zzzz: 1}, {}, {}]\n")));
}

}  // namespace
}  // namespace tendril
