// The interface's command parser (app/interface/command_parser.h, docs/INTERFACE.md,
// Validation): what each command becomes, and the error each bad request is answered with.
#include <gtest/gtest.h>

#include <string>

#include "app/interface/command_parser.h"

namespace tendril::app {
namespace {

std::string ErrorOf(const std::string& text) {
  ParsedCommand c;
  std::string error;
  EXPECT_FALSE(ParseCommand(text, &c, &error)) << text;
  return error;
}

ParsedCommand Parse(const std::string& text) {
  ParsedCommand c;
  std::string error;
  EXPECT_TRUE(ParseCommand(text, &c, &error)) << text << ": " << error;
  return c;
}

TEST(InterfaceParser, CommandsBecomeTheirFields) {
  ParsedCommand c = Parse(R"({"cmd": "set_target", "position": [0.01, -0.02, 0.3], "id": "a"})");
  EXPECT_EQ(c.kind, CommandKind::kSetTarget);
  EXPECT_EQ(c.position, Vec3(0.01, -0.02, 0.3));
  EXPECT_EQ(c.id, "\"a\"");
  c = Parse(R"({"cmd": "twist", "linear": [0, 0.01, 0]})");
  EXPECT_EQ(c.linear, Vec3(0, 0.01, 0));
  EXPECT_EQ(c.ttl, 0.1);
  c = Parse(R"({"cmd": "move_obstacle", "name": "sphere-1", "velocity": [0.01, 0, 0]})");
  EXPECT_EQ(c.obstacle.name, "sphere-1");
  EXPECT_TRUE(c.has_velocity && !c.has_center);
  c = Parse(R"({"cmd": "add_obstacle", "obstacle": {"capsule": {"a": [0, 0, 0.2],
             "b": [0, 0.1, 0.2], "radius": 0.01}}})");
  ASSERT_EQ(c.added.kind(), ObstacleKind::kCapsule);
  EXPECT_EQ(std::get<CapsuleShape>(c.added.shape).b, Vec3(0, 0.1, 0.2));
  c = Parse(R"({"cmd": "set_params", "params": {"rho0": 0.03, "method": "pf"}})");
  ASSERT_EQ(c.params.size(), 2u);
  PlannerParams p;
  p.rho0 = 0.01;
  ApplyParamEdits(c.params, &p);
  EXPECT_EQ(p.rho0, 0.03);
  EXPECT_EQ(Parse(R"({"cmd": "step", "n": 7})").steps, 7);
}

TEST(InterfaceParser, BadRequestsNameWhatIsWrong) {
  EXPECT_NE(ErrorOf("{").find("malformed JSON"), std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMaxRequestBytes + 1, ' ')).find("over the limit of 65536"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "hold", "now": true})").find("unknown key 'now' in hold"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "twist", "linear": [0, 0, "x"]})").find("'linear[2]'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "twist", "linear": [0, 0, 1e309]})").find("not a finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "twist", "linear": [0, 0, 0], "ttl": 2})").find("(0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "set_target", "position": [0, 0]})").find("[x, y, z]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "set_params", "params": {"rho0": 0}})").find("'rho0' must be"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "set_params", "params": {"method": "magic"}})").find("magic"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "move_obstacle", "obstacle_id": 0, "name": "x", "center": [0,0,0]})")
                .find("one of them"),
            std::string::npos);
  // An index shifts when an earlier obstacle is deleted: refused, saying what to give instead.
  for (const char* by_index : {R"({"cmd": "move_obstacle", "index": 0, "center": [0, 0, 0]})",
                               R"({"cmd": "remove_obstacle", "index": 1})",
                               R"({"cmd": "remove_obstacle", "index": 1, "obstacle_id": 1})"}) {
    const std::string e = ErrorOf(by_index);
    EXPECT_NE(e.find("'index' is not accepted"), std::string::npos) << e;
    EXPECT_NE(e.find("'obstacle_id' or 'name'"), std::string::npos) << e;
  }
  EXPECT_NE(
      ErrorOf(R"({"cmd": "add_obstacle", "obstacle": {"points": "cloud.xyz"}})").find("no files"),
      std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "add_obstacle", "obstacle": {"center": [0, 0, 0], "radius": -1}})")
                .find("radius"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": "load_scenario", "name": "/etc/passwd"})").find("not a path"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"cmd": 3})").find("missing 'cmd'"), std::string::npos);
}

}  // namespace
}  // namespace tendril::app
