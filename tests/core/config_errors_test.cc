// Errors that teach (docs/KEYS.md, Errors): an unknown key is named with the nearest known one,
// a wrong shape shows the expected form, a robot name that is not found says where it looked and
// how to give a file, and `--set KEY=VALUE` is validated as the file's keys are, naming the --set.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>

#include "core/base/config_error.h"
#include "core/base/yaml_reader.h"
#include "core/world/scenario.h"
#include "core/world/scenario_overrides.h"

namespace tendril {
namespace {

// A scenario that loads; cases replace one piece of it.
const char kGood[] =
    "name: t\n"
    "robot: paper-sim\n"
    "planner: {method: pf, slowdown: {clearance: 0.01, min_scale: 0.1}}\n"
    "sim: {duration: 1}\n"
    "target: {position: [0.05, 0.05, 0.33]}\n"
    "obstacles:\n"
    "  - {center: [0.1, 0, 0.3], radius: 0.01}\n";

std::string Write(const std::string& body, const std::string& name = "s.yaml") {
  static std::string dir;
  if (dir.empty()) {
    std::string tmpl = std::string(getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp") + "/errXXXXXX";
    dir = mkdtemp(tmpl.data());
  }
  const std::string path = dir + "/" + name;
  std::ofstream(path) << body;
  return path;
}

std::string Error(const std::string& body, const std::vector<std::string>& sets = {}) {
  const std::string path = Write(body);
  try {
    LoadScenario(path, sets);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    return what.rfind(path, 0) == 0 ? "FILE" + what.substr(path.size()) : what;
  }
  return "no error";
}

std::string Replaced(const std::string& from, const std::string& to) {
  std::string body = kGood;
  const size_t at = body.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return body.replace(at, from.size(), to);
}

TEST(ConfigErrors, TheGoodFileLoads) { EXPECT_EQ(Error(kGood), "no error"); }

TEST(ConfigErrors, NearestKeyOfEditDistance) {
  const std::vector<std::string> keys = {"center", "radius", "velocity", "mesh"};
  EXPECT_EQ(YamlReader::Nearest("centre", keys), "center");
  EXPECT_EQ(YamlReader::Nearest("Radius", keys), "radius");
  EXPECT_EQ(YamlReader::Nearest("velocty", keys), "velocity");
  EXPECT_EQ(YamlReader::Nearest("colour", keys), "");  // nothing close: no guess
  EXPECT_EQ(YamlReader::Nearest("x", keys), "");
}

TEST(ConfigErrors, UnknownKeysAreNamedWithTheNearestKnownOne) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"{center: [0.1, 0, 0.3], radius: 0.01}", "{centre: [0.1, 0, 0.3], radius: 0.01}",
       "FILE:7: unknown key 'centre' in obstacle: did you mean 'center'?"},
      {"radius: 0.01}", "radius: 0.01, velocty: [0, 0, 0]}",
       "FILE:7: unknown key 'velocty' in obstacle: did you mean 'velocity'?"},
      {"{method: pf,", "{methd: pf,",
       "FILE:3: unknown key 'methd' in planner: did you mean 'method'?"},
      {"min_scale: 0.1", "min_scal: 0.1",
       "FILE:3: unknown key 'min_scal' in slowdown: did you mean 'min_scale'?"},
      {"sim: {duration: 1}", "sim: {duraton: 1}",
       "FILE:4: unknown key 'duraton' in sim: did you mean 'duration'?"},
      {"target: {position:", "target: {postion:",
       "FILE:5: unknown key 'postion' in target: did you mean 'position'?"},
      {"planner:", "planer:", "FILE:3: unknown key 'planer' in scenario: did you mean 'planner'?"},
  };
  for (const Case& c : cases) {
    const std::string e = Error(Replaced(c.from, c.to));
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << c.to << " -> " << e;
  }
  // Without a likely typo, the allowed keys are listed and nothing is guessed.
  const std::string e = Error(Replaced("sim: {duration: 1}", "sim: {colour: 1}"));
  EXPECT_EQ(e.rfind("FILE:4: unknown key 'colour' in sim (expected one of: dt, duration", 0), 0u)
      << e;
}

TEST(ConfigErrors, UnknownRobotFileKeysToo) {
  const std::string robot =
      Write("name: r\nsegments:\n  - {length: 0.1, tendon_radus: 0.01}\n", "r.yaml");
  try {
    LoadRobotModel(robot);
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(robot + ":3: unknown key 'tendon_radus' in segment: did "
                                                 "you mean 'tendon_radius'?"),
              std::string::npos)
        << e.what();
  }
}

TEST(ConfigErrors, AWrongShapeShowsTheExpectedForm) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"{center: [0.1, 0, 0.3], radius: 0.01}", "{box: [0.1, 0.1, 0.1]}",
       "FILE:7: 'box' must be a mapping, {size: [x, y, z]}"},
      {"{center: [0.1, 0, 0.3], radius: 0.01}", "{capsule: 0.01}",
       "FILE:7: 'capsule' must be a mapping, {a: [x, y, z], b: [x, y, z], radius: r}"},
      {"{center: [0.1, 0, 0.3], radius: 0.01}",
       "{box: {size: [0.02, 0.02, 0.02]}, center: [0.1, 0, 0.3]}",
       "FILE:7: 'center' places a sphere; a box is placed with 'pose: [x, y, z, roll, pitch, "
       "yaw]'"},
      {"{center: [0.1, 0, 0.3], radius: 0.01}", "{points: [[0, 0, 0]], center: [0.1, 0, 0.3]}",
       "FILE:7: 'center' places a sphere; a point set is placed with 'pose: "},
      {"{center: [0.1, 0, 0.3], radius: 0.01}", "{center: 0.1, radius: 0.01}",
       "FILE:7: 'center' must be a list of 3 numbers, [x, y, z]"},
      {"{center: [0.1, 0, 0.3], radius: 0.01}", "0.01",
       "FILE:7: an obstacle must be a mapping, one of {center: [x, y, z], radius: r}, {box: "
       "{size: [x, y, z]}}"},
      {"slowdown: {clearance: 0.01, min_scale: 0.1}", "slowdown: 0.01",
       "FILE:3: 'slowdown' must be a mapping, {clearance: ..., min_scale: ...}"},
  };
  for (const Case& c : cases) {
    const std::string e = Error(Replaced(c.from, c.to));
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << c.to << " -> " << e;
  }
}

TEST(ConfigErrors, ARobotNameNotFoundSaysWhereItLookedAndHowToGiveAFile) {
  const std::string e = Error(Replaced("robot: paper-sim", "robot: myarm"));
  EXPECT_EQ(e.rfind("FILE:2: robot 'myarm': no robot named 'myarm' (looked for ", 0), 0u) << e;
  EXPECT_NE(e.find("config/robots/myarm.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("shipped robots: "), std::string::npos) << e;
  EXPECT_NE(e.find("paper-sim"), std::string::npos) << e;
  EXPECT_NE(e.find("'myarm.yaml'"), std::string::npos) << e;
  // And that way works: a file next to the scenario, named with .yaml.
  Write("name: myarm\nsegments:\n  - {length: 0.1}\n", "myarm.yaml");
  EXPECT_EQ(Error(Replaced("robot: paper-sim\n", "robot: myarm.yaml\n")), "no error");
}

TEST(ConfigErrors, SetOverridesTheFileAndIsValidatedLikeIt) {
  const std::string path = Write(kGood);
  const Scenario sc = LoadScenario(
      path, {"planner.sigma=0.004", "sim.duration=5", "planner.distance_from=surface",
             "target.position=[0.01, 0.02, 0.3]", "obstacles.1.radius=0.02", "sim.duration=6"});
  EXPECT_EQ(sc.planner.sigma, 0.004);
  EXPECT_EQ(sc.sim.duration, 6);  // the later --set wins
  EXPECT_EQ(sc.planner.distance_from, DistanceFrom::kSurface);
  EXPECT_EQ(sc.target.position, Vec3(0.01, 0.02, 0.3));
  EXPECT_EQ(std::get<SphereShape>(sc.obstacles.at(0).shape).radius, 0.02);
  // A key the file does not have yet, in a map it does not have yet.
  const Scenario sd = LoadScenario(path, {"initial.base=[0, 0, 0.01, 0, 0, 0]"});
  EXPECT_EQ(sd.initial_q[2], 0.01);

  struct Case {
    std::string set, expect;
  };
  const std::vector<Case> cases = {
      {"planner.sigma=-1", "--set planner.sigma=-1: 'sigma' must be >= 0, got -1"},
      {"sim.duration=abc", "--set sim.duration=abc: 'duration' must be a number, got 'abc'"},
      {"planner.sigmaa=1",
       "--set planner.sigmaa=1: unknown key 'sigmaa' in planner: did you mean 'sigma'?"},
      {"planer.sigma=1",
       "--set planer.sigma=1: unknown key 'planer' in scenario: did you mean "
       "'planner'?"},
      {"planner.method=magic", "--set planner.method=magic: unknown planner method 'magic'"},
      {"planner.sigma", "--set planner.sigma: expected KEY=VALUE"},
      {"planner.sigma=", "--set planner.sigma=: VALUE is empty"},
      {"planner..sigma=1", "--set planner..sigma=1: KEY has an empty part"},
      {"sim.duration.x=1", "--set sim.duration.x=1: 'sim.duration' is not a mapping"},
      {"obstacles.3.radius=1",
       "--set obstacles.3.radius=1: 'obstacles' is a list of 1; '3' must "
       "be an entry's number, 1..1"},
      {"target.position=[1, 2]",
       "--set target.position=[1, 2]: 'position' must have 3 entries, got 2"},
      {"planner.slowdown=1", "--set planner.slowdown=1: 'slowdown' must be a mapping"},
  };
  for (const Case& c : cases) {
    const std::string e = Error(kGood, {c.set});
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << c.set << " -> " << e;
  }
  // An error in the file itself still names the file's line, with a --set beside it.
  const std::string e = Error(Replaced("duration: 1", "duration: -1"), {"planner.sigma=0.004"});
  EXPECT_EQ(e.rfind("FILE:4: 'duration' must be > 0", 0), 0u) << e;
}

}  // namespace
}  // namespace tendril
