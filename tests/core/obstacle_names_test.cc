// Obstacle names (docs/KEYS.md, Obstacles; docs/ARCHITECTURE.md, The obstacle table): the
// optional `name:` of every kind, its validation with the file's line, and the name kept by the
// world's edits, by a saved scenario and by a recording's obstacle table.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/base/config_error.h"
#include "core/loop/simulation.h"
#include "core/record/recorded_world.h"
#include "core/record/recording.h"
#include "core/world/scenario.h"
#include "core/world/world.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

std::string WithObstacles(const std::string& obstacles) {
  return "name: named\nrobot: paper-sim\nsim: {dt: 0.001, duration: 0.3}\n"
         "target: {at_tip: true}\nobstacles:\n" +
         obstacles;
}

// Every kind with a name, and one sphere without.
constexpr const char* kNamed =
    "  - {name: ball, center: [0.06, 0.0, 0.25], radius: 0.01}\n"
    "  - {center: [-0.06, 0.0, 0.25], radius: 0.01}\n"
    "  - {name: door.left, box: {size: [0.02, 0.03, 0.04]}, pose: [0.07, 0.03, 0.2, 0, 0, 0]}\n"
    "  - {name: pipe_1, capsule: {a: [0, 0, 0], b: [0, 0, 0.05], radius: 0.005}, "
    "pose: [0, 0.08, 0.2, 0, 0, 0]}\n"
    "  - {name: \"1.5\", points: [[0, 0, 0], [0.01, 0, 0]], radius: 0.002, "
    "pose: [0, -0.08, 0.2, 0, 0, 0]}\n";

std::vector<std::string> Names(const std::vector<WorldObstacle>& obstacles) {
  std::vector<std::string> names;
  for (const WorldObstacle& o : obstacles) names.push_back(o.name);
  return names;
}

const std::vector<std::string> kNames = {"ball", "", "door.left", "pipe_1", "1.5"};

std::string LoadError(const std::string& obstacles) {
  try {
    LoadScenarioFromYaml(WithObstacles(obstacles), "s.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "loaded";
}

TEST(ObstacleNames, EveryKindTakesAName) {
  const Scenario sc = LoadScenarioFromYaml(WithObstacles(kNamed), "named.yaml");
  EXPECT_EQ(Names(sc.obstacles), kNames);
}

TEST(ObstacleNames, ABadNameIsRefusedWithItsLine) {
  // Characters outside [A-Za-z0-9_.-].
  EXPECT_EQ(LoadError("  - {name: 'a b', center: [0, 0, 0]}\n"),
            "s.yaml:6: obstacle name 'a b': only letters, digits, '_', '.' and '-' are allowed");
  // The interface's names of unnamed obstacles, by id or by index, of any kind.
  for (const char* taken : {"sphere-3", "box-12", "points-i2", "mesh-0"}) {
    const std::string e = LoadError(std::string("  - {name: ") + taken + ", center: [0, 0, 0]}\n");
    EXPECT_NE(e.find("is of the form <kind>-<n>"), std::string::npos) << taken << ": " << e;
  }
  // Names that only look like them are names.
  EXPECT_EQ(LoadError("  - {name: sphere-3a, center: [0, 0, 0]}\n"
                      "  - {name: boxes-3, center: [1, 0, 0]}\n"
                      "  - {name: sphere-, center: [2, 0, 0]}\n"),
            "loaded");
  EXPECT_EQ(LoadError("  - {name: '', center: [0, 0, 0]}\n"),
            "s.yaml:6: an obstacle name has 1 to 64 characters, got 0");
  EXPECT_NE(LoadError("  - {name: " + std::string(65, 'x') + ", center: [0, 0, 0]}\n")
                .find("1 to 64 characters, got 65"),
            std::string::npos);
  // Unique within the scenario, whatever the kinds.
  EXPECT_EQ(LoadError("  - {name: a, center: [0, 0, 0]}\n"
                      "  - {name: a, box: {size: [0.01, 0.01, 0.01]}}\n"),
            "s.yaml:7: obstacle name 'a' is given twice");
}

TEST(ObstacleNames, ASavedScenarioLoadsBackWithItsNames) {
  const Scenario sc = LoadScenarioFromYaml(WithObstacles(kNamed), "named.yaml");
  const std::string yaml = ScenarioToYaml(sc);
  EXPECT_NE(yaml.find("name: \"1.5\""), std::string::npos) << yaml;  // quoted: not a number
  const Scenario back = LoadScenarioFromYaml(yaml, "back.yaml");
  EXPECT_EQ(Names(back.obstacles), kNames);
  // Without names the text has no name key (the paper's recordings keep their header).
  const Scenario paper = LoadScenario("a1-moving-obstacles");
  const std::string plain = ScenarioToYaml(paper);
  EXPECT_EQ(plain.find("{name"), std::string::npos) << plain;
}

TEST(ObstacleNames, TheWorldKeepsANameThroughEditsAndKeepsNamesUnique) {
  const Scenario sc = LoadScenarioFromYaml(WithObstacles(kNamed), "named.yaml");
  World w(sc);
  w.Move(0, Vec3(0.1, 0, 0.2), 0.1);
  w.SetVelocity(0, Vec3(0.01, 0, 0), 0.1);
  w.SetDragged(0, true, 0.2);
  WorldObstacle bigger = w.obstacles()[2];
  bigger.name.clear();
  bigger.shape = BoxShape{Vec3(0.05, 0.05, 0.05)};
  w.Replace(2, bigger);  // a new shape without a name keeps the old name
  w.Remove(1);
  EXPECT_EQ(Names(w.obstacles()), (std::vector<std::string>{"ball", "door.left", "pipe_1", "1.5"}));
  EXPECT_EQ(w.FindByName("pipe_1"), 2);
  EXPECT_EQ(w.FindByName("nothing"), -1);
  EXPECT_EQ(w.FindByName(""), -1);
  // A copy of a named obstacle does not take its name; a free name is kept.
  WorldObstacle copy = w.obstacles()[0];
  copy.id = -1;
  const int c = w.Add(copy);
  EXPECT_EQ(w.obstacles()[c].name, "");
  copy.name = "another";
  EXPECT_EQ(w.obstacles()[w.Add(copy)].name, "another");
  // Saved and reloaded: the names are the scenario's.
  const Scenario saved = w.ToScenario(sc, 0.3);
  EXPECT_EQ(Names(saved.obstacles),
            (std::vector<std::string>{"ball", "door.left", "pipe_1", "1.5", "", "another"}));
}

TEST(ObstacleNames, EventsNameANamedObstacle) {
  WorldObstacle box = WorldObstacle::Of(BoxShape{Vec3(0.04, 0.02, 0.01)});
  box.name = "door";
  EXPECT_EQ(box.Describe(), "'door' box 0.0400 x 0.0200 x 0.0100");
}

// Runs `sc` for `cycles` cycles into a recording at `path`, calling edit(world, cycle) first.
template <typename Edit>
Recording Record(const Scenario& sc, const std::string& path, int cycles, Edit edit) {
  Simulation sim(sc);
  EXPECT_TRUE(sim.Start(nullptr));
  RecordingWriter writer;
  std::string error;
  EXPECT_TRUE(writer.Open(path, sim, &error)) << error;
  for (int c = 0; c < cycles; ++c) {
    edit(sim.world(), c, sim.time());
    sim.Step();
    writer.WriteCycle(sim);
  }
  writer.Close();
  return LoadRecording(path);
}

TEST(ObstacleNames, ARecordingKeepsTheNames) {
  const testing_support::TempDir dir("obstacle-names");
  const Scenario sc = LoadScenarioFromYaml(WithObstacles(kNamed), dir.File("named.yaml"));
  // The operator deletes the unnamed sphere and adds a named one.
  const Recording rec = Record(sc, dir.File("named.trec"), 200, [](World& w, int c, double now) {
    if (c == 100) w.Remove(w.IndexOf(1));
    if (c == 150) {
      WorldObstacle o = WorldObstacle::Sphere(Vec3(0, 0.1, 0.3), 0.01);
      o.name = "late";
      o.time = now;
      w.Add(o);
    }
  });
  ASSERT_FALSE(rec.tables.empty());
  RecordedWorld recorded;
  EXPECT_EQ(Names(recorded.At(rec, 50, sc)), kNames);
  EXPECT_EQ(Names(recorded.At(rec, 120, sc)),
            (std::vector<std::string>{"ball", "door.left", "pipe_1", "1.5"}));
  EXPECT_EQ(Names(recorded.At(rec, 199, sc)),
            (std::vector<std::string>{"ball", "door.left", "pipe_1", "1.5", "late"}));
  EXPECT_EQ(recorded.At(rec, 199, sc).back().id, 5);
}

TEST(ObstacleNames, NamedSpheresInOrderAreNamedInTheirRecording) {
  // Spheres only, ids in order: the names alone make the table (else replay would not have
  // the one added by name below); without names no table is written (AWorldOfSpheresInOrder).
  const testing_support::TempDir dir("obstacle-names");
  const Scenario sc = LoadScenarioFromYaml(
      WithObstacles("  - {center: [0.06, 0.0, 0.25], radius: 0.01}\n"), dir.File("s.yaml"));
  const Recording rec = Record(sc, dir.File("s.trec"), 60, [](World& w, int c, double now) {
    if (c != 30) return;
    WorldObstacle o = WorldObstacle::Sphere(Vec3(0, 0.1, 0.3), 0.01);
    o.name = "added";
    o.time = now;
    w.Add(o);
  });
  ASSERT_EQ(rec.tables.size(), 1u);
  EXPECT_EQ(rec.tables[0].first_cycle, 30u);
  RecordedWorld recorded;
  EXPECT_EQ(Names(recorded.At(rec, 10, sc)), (std::vector<std::string>{""}));
  EXPECT_EQ(Names(recorded.At(rec, 40, sc)), (std::vector<std::string>{"", "added"}));
}

}  // namespace
}  // namespace tendril
