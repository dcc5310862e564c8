// The interface's publications as JSON text (docs/INTERFACE.md, State and Events): a snapshot
// becomes one `state` object, a worker event or an interface note one `event` object. Runs on
// the interface thread, never on the planner's.
#pragma once

#include <cstdint>
#include <string>

#include "app/worker/worker_types.h"

namespace tendril::app {

inline constexpr int kInterfaceSchemaVersion = 1;

// The state object: `seq` is the publication's number on the interface (gapless), the rest is
// the snapshot's (docs/INTERFACE.md, State: every key with its unit and frame).
std::string StateJson(const Snapshot& s, uint64_t seq);

// An event object {v, seq, t, kind, name, detail, source}: kind "worker" (a fault, HOLD, re-arm,
// scenario load, an applied command as the worker logs it) or "interface" (a command error, the
// watchdog, a client).
std::string EventJson(uint64_t seq, double t, const std::string& kind, const std::string& name,
                      const std::string& detail, const std::string& source);

// The name by which states name an obstacle: its own name (a scenario's `name:`) if it has
// one, else its kind and its stable id ("sphere-3"), "<kind>-i<index>" for one without an id
// yet. Requests may address it by this name or by the kind and id.
std::string ObstacleDisplayName(const WorldObstacle& o, int index);

// The live world (a snapshot's scenario) as scenario JSON: the scenario file's keys, converted
// from the YAML the scenario writer produces, so that a client may store it as a file.
std::string WorldJson(const Snapshot& s);

}  // namespace tendril::app
