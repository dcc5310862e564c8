// The interface's command parser and validator (docs/INTERFACE.md, Commands): one request's
// text in, a checked command or the error to answer with out. Pure: no sockets, no worker, no
// files; every message from the network passes here before anything reaches the planner.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/types.h"
#include "core/planner/param_table.h"
#include "core/planner/planner_params.h"
#include "core/world/obstacle.h"

namespace tendril::app {

inline constexpr size_t kMaxRequestBytes = 64 * 1024;
inline constexpr double kMaxPositionM = 10;       // |coordinate| of positions and centres [m]
inline constexpr double kMaxSpeedMps = 1;         // |linear| of twists, obstacle velocities [m/s]
inline constexpr double kDefaultTwistTtlS = 0.1;  // the watchdog's time-to-live [s]
inline constexpr double kMaxTwistTtlS = 1;
inline constexpr int kMaxSteps = 10000;

enum class CommandKind {
  kSetTarget,
  kTwist,
  kMoveObstacle,
  kAddObstacle,
  kRemoveObstacle,
  kHold,
  kRearm,
  kPause,
  kResume,
  kStep,
  kSetParams,
  kLoadScenario,
  kGetWorld,
  kGetState,
  kPing,
};
const char* CommandName(CommandKind kind);

// An obstacle addressed by its stable id in the obstacle table (docs/ARCHITECTURE.md, The
// obstacle table) or by name ("sphere-3"); never by its place in the list, which shifts.
struct ObstacleRef {
  int id = -1;       // -1: not by id
  std::string name;  // "": not by name
};

// One parameter edit: the table's row and the value (a number, or a choice's index).
struct ParamEdit {
  const ParamRow* row = nullptr;
  double value = 0;
};

struct ParsedCommand {
  CommandKind kind = CommandKind::kPing;
  std::string id;                // the request's "id" echoed in the reply, as JSON text ("" none)
  Vec3 position = Vec3::Zero();  // set_target, world [m]
  Vec3 linear = Vec3::Zero();    // twist, world [m/s]
  double ttl = kDefaultTwistTtlS;
  ObstacleRef obstacle;  // move_obstacle, remove_obstacle
  bool has_center = false, has_velocity = false;
  Vec3 center = Vec3::Zero();     // move_obstacle: where it is now, world [m]
  Vec3 velocity = Vec3::Zero();   // move_obstacle: its velocity from now on [m/s]
  WorldObstacle added;            // add_obstacle
  int steps = 1;                  // step
  std::vector<ParamEdit> params;  // set_params, in the request's order
  std::string scenario;           // load_scenario: a name in config/scenarios
};

// Parses and validates one request. On failure returns false with *error naming the key and
// what is wrong ("'position'[1]: not a finite number"); *out is then unspecified, but out->id
// is set whenever the request had a readable "id". Never throws.
bool ParseCommand(std::string_view text, ParsedCommand* out, std::string* error);

// Applies the (already range-checked) parameter edits to `params`.
void ApplyParamEdits(const std::vector<ParamEdit>& edits, PlannerParams* params);

}  // namespace tendril::app
