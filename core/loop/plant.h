// The thing the planner drives: a simulated arm or the connected prototype (docs/ARCHITECTURE.md,
// Threads).
//
// The worker calls, once per cycle and from one thread only:
//   Read(&reading)  -> the current actuator state and measurements;
//   Command(qdot, dt) -> actuator velocities for the next dt seconds.
// A plant that detects a fault (stale or invalid sensor data, link loss, non-finite command)
// reports it in PlantStatus; the caller then goes to HOLD (tendon velocities ramp to zero) and
// resumes only after the operator re-arms.
#pragma once

#include <array>
#include <string>

#include "core/base/types.h"

namespace tendril {

class TrueBody;  // core/loop/realistic_plant.h

inline constexpr int kMaxTrackedObstacles = 4;

struct PlantReading {
  double time_s = 0;          // plant clock [s]
  VecQ q;                     // actuator state (base pose, tendon lengths) [m, rad]
  bool tip_measured = false;  // true when a tracker measured the tip this cycle
  Vec3 tip = Vec3::Zero();    // measured tip position in world frame [m]
  // The tip coil's axis (the backbone tangent at the tip, world, unit) when the tracker gives it.
  bool tip_axis_measured = false;
  Vec3 tip_axis = Vec3::UnitZ();
  // Plant-clock time at which the tip was measured [s]; < 0: at time_s (no latency known).
  double tip_time_s = -1;
  // Obstacles the plant itself measures (the prototype's obstacle coil); 0 for the simulator.
  int num_tracked_obstacles = 0;
  std::array<Vec3, kMaxTrackedObstacles> tracked_obstacles{};
};

enum class PlantFault {
  kNone = 0,
  kTrackerLost,     // no frames for too long, link closed
  kTrackerInvalid,  // CRC errors, implausible pose, missing tool, ERRORxx
  kTrackerStale,    // frame counter stopped or went back
  kDriveTimeout,    // no reply from a drive
  kDriveFault,      // drive reported a fault / EMCY
  kBadCommand,      // non-finite or out-of-range command refused
  kLimit,           // hard tendon limit breached
};

const char* PlantFaultName(PlantFault f);

struct PlantStatus {
  PlantFault fault = PlantFault::kNone;
  std::string detail;  // human-readable: device and what was received
  bool ok() const { return fault == PlantFault::kNone; }
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual const char* Name() const = 0;
  // Connects / resets and reads the state back before motion; false with *error on failure.
  virtual bool Start(std::string* error) = 0;
  // Brings actuators to rest and releases devices. Safe to call twice.
  virtual void Stop() = 0;
  virtual PlantStatus Read(PlantReading* reading) = 0;
  // qdot has the robot's dof() entries [m/s, rad/s]; applied for dt seconds.
  virtual PlantStatus Command(const VecQ& qdot, double dt) = 0;
  // The arm's true backbone when the plant knows it (a simulated plant that is not the planner's
  // model: docs/USER_GUIDE.md, A plant that is not the model), for the run's metrics; null when the
  // planner's model of the read state is all there is.
  virtual const TrueBody* true_body() const { return nullptr; }
  // True when the measured tip is the model's tip of the read state (an ideal simulated arm);
  // false for an arm that is not the model, whose scenario `at_tip` targets then start at the
  // tip it measured (docs/USER_GUIDE.md, Homing and the backbone observer).
  virtual bool measures_model_tip() const { return true; }
};

}  // namespace tendril
