// The fixed description of a tendon-driven multi-segment continuum arm on a 6-DOF base.
// Const after loading; shared by all threads (docs/ARCHITECTURE.md, Code conventions: model, state,
// workspace).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/base/types.h"

namespace tendril {

struct SegmentSpec {
  double tendon_radius = 0.0134;  // d: distance of the tendons from the backbone [m]
  double normal_length = 0.12;    // L: tendon length without strain [m]
  double max_strain = 0.3;        // zeta: tendons stay inside (1 +- zeta) L
  double tendon_offset = 0.0;     // angle of tendon 1 from the segment base frame's x-axis [rad]
  double body_radius = 0.0134;    // radius of the arm's body, for clearance and drawing [m]

  double MinLength() const { return (1.0 - max_strain) * normal_length; }
  double MaxLength() const { return (1.0 + max_strain) * normal_length; }
};

// Actuator speed limits of the simulated plant (and of the drives' velocity clamp).
struct ActuatorLimits {
  double tendon_speed = 0.02;       // [m/s]
  double base_linear_speed = 0.05;  // [m/s]
  double base_angular_speed = 0.5;  // [rad/s]
};

// The prototype's three EPOS4 drives on one serial line (robot file key `drives`). Tendon j of
// segment 1 is driven by node_ids[j]; a positive motor turn lengthens (releases) the tendon.
struct DriveConfig {
  double gear_ratio = 128;       // motor turns per pulley turn
  double pulley_radius = 0.005;  // tendon pulley radius [m]
  int counts_per_turn = 2048;    // encoder counts per motor turn (quadcounts)
  std::array<int, 3> node_ids = {1, 2, 3};
  int baud = 115200;
  double max_accel = 0.2;       // tendon acceleration limit: slew and HOLD ramp [m/s^2]
  double reply_timeout = 0.02;  // a reply later than this is late: counted, not a fault [s]
  // HOLD (drive-timeout) when a drive has given no fresh state for this long, or has missed
  // `max_missed` exchanges in a row (docs/DEVICES.md, Timing) [s].
  double stale_limit = 0.08;
  int max_missed = 3;
};

// The NDI Aurora (robot file key `tracker`): tip coil and obstacle coil, both 5-DOF.
struct TrackerConfig {
  int baud = 115200;
  Iso3 tracker_to_base = Iso3::Identity();  // maps tracker-frame points [m] into world [m]
  int tip_tool = 0;                         // index of the tip coil among enabled handles
  int obstacle_tool = 1;                    // index of the obstacle coil (-1: none)
  double obstacle_radius = 0.01;            // radius of the obstacle marked by the coil [m]
  double max_frame_age = 0.09;              // frame older than this -> fault [s]
  double max_rms_mm = 2.0;                  // higher RMS error -> implausible pose [mm]
  double max_jump = 0.03;                   // tip moving more than this between frames [m]
};

inline constexpr std::array<const char*, 6> kBaseDofNames = {"x", "y", "z", "roll", "pitch", "yaw"};

struct RobotModel {
  std::string name;
  std::vector<SegmentSpec> segments;
  std::array<double, 6> base_pose{};  // initial [x, y, z, roll, pitch, yaw] (m, rad)
  std::array<bool, 6> base_locked{};  // locked DOFs keep their value, no Jacobian column
  ActuatorLimits limits;
  DriveConfig drives;
  TrackerConfig tracker;

  int num_segments() const { return static_cast<int>(segments.size()); }
  int dof() const { return 3 * num_segments() + kBaseDof; }
  // Sum of normal lengths: the length of the straight arm [m].
  double NominalLength() const;
  // q with the base at base_pose and every tendon at its normal length (straight arm).
  VecQ NeutralQ() const;
  // Checks sizes and ranges; throws std::invalid_argument naming the field.
  void Validate() const;
};

// Loads config/robots/<name>.yaml (when `name_or_path` has no '/' and no ".yaml") or a file.
// Throws ConfigError "file:line: what is wrong".
RobotModel LoadRobotModel(const std::string& name_or_path);
// Resolves a robot name to its file in the source tree's config/robots.
std::string RobotPath(const std::string& name_or_path);
// Root folder of config/ (TENDRIL_CONFIG_DIR env var overrides the source tree).
std::string ConfigDir();

}  // namespace tendril
