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

// How one tendon runs from its motor through the segments to its anchor at the end of its own
// segment (docs/CALIBRATION.md, The model). Tendon t = 3 i + j (segment i, tendon j, 0-based)
// passes through segments 0..i; entries beyond i are unused.
struct TendonRoute {
  // Angle around the backbone from segment k's base-frame x-axis [rad], and distance from the
  // backbone [m], in each segment k the tendon passes through.
  std::array<double, kMaxSegments> angle{};
  std::array<double, kMaxSegments> distance{};
  double zero_offset = 0;  // actuator reading at which the tendon has its nominal length [m]
  double slack = 0;        // half-width of the tendon's dead band around that reading [m]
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
  double stale_limit = 0.09;
  int max_missed = 3;
};

// The NDI Aurora (robot file key `tracker`): tip coil and obstacle coil, both 5-DOF.
struct TrackerConfig {
  int baud = 115200;
  Iso3 tracker_to_base = Iso3::Identity();  // maps tracker-frame points [m] into world [m]
  int tip_tool = 0;                         // index of the tip coil among enabled handles
  int obstacle_tool = 1;                    // index of the obstacle coil (-1: none)
  double obstacle_radius = 0.01;            // radius of the obstacle marked by the coil [m]
  double max_frame_age = 0.08;              // frame older than this -> fault [s]
  double max_rms_mm = 2.0;                  // higher RMS error -> implausible pose [mm]
  double max_jump = 0.03;                   // tip moving more than this between frames [m]
  // The tip coil's offset from the backbone's end along the last segment's tangent [m].
  double tip_marker_offset = 0;
};

// How the simulated arm differs from the constant-curvature model (robot file key `plant_model`;
// docs/CONVENTIONS.md, Scenario and robot files). Every default is the ideal plant: a robot file
// without the block simulates exactly the planner's model.
struct PlantModelConfig {
  double tendon_stiffness = 0;       // EA of a tendon [N]; 0: inextensible
  double pretension = 0;             // tension every tendon carries at rest [N]
  double slack = 0;                  // dead band around the normal length per tendon [m]
  double backlash = 0;               // half-width of the friction play band per tendon [m]
  double bending_stiffness = 0;      // EI of the backbone [N m^2]; 0: no gravity sag
  double mass_per_length = 0;        // backbone mass per length [kg/m]; 0: no gravity sag
  Vec3 gravity = Vec3(0, 0, -9.81);  // world [m/s^2]
  double tracker_axis_noise = 0;     // 1 sigma of the tracked tip axis per component [rad]
  // The arm's true tendon routing, zero offsets and per-tendon slack (one route per tendon); when
  // set, the plant moves its motors by the model's routing and bends by this one, with this slack
  // in place of `slack` (docs/CALIBRATION.md). Empty: tendons act per segment as the model says.
  std::vector<TendonRoute> routing;

  // True when the plant is the constant-curvature model (nothing set).
  bool Ideal() const {
    return tendon_stiffness == 0 && slack == 0 && backlash == 0 && routing.empty() &&
           (bending_stiffness == 0 || mass_per_length == 0);
  }
  // True when the gravity sag of the backbone is modelled.
  bool Sags() const { return bending_stiffness > 0 && mass_per_length > 0; }
};

// Homing from the tracker and the backbone observer (robot file key `estimation`).
struct EstimationConfig {
  double homing_tolerance = 0.005;       // tracked tip vs fitted model tip, refuse beyond [m]
  double homing_axis_tolerance = 0.087;  // tracked tip axis vs fitted model axis [rad]
  double homing_prior_sigma = 0.01;      // 1 sigma of the encoders' belief per tendon [m]
  double tracker_sigma = 0.0005;         // tracked tip position, 1 sigma per axis [m]
  double axis_sigma = 0.01;              // tracked tip axis, 1 sigma per component [rad]
  double offset_sigma = 0.001;           // initial 1 sigma of effective - motor tendon length [m]
  double offset_walk = 0.0002;           // random walk of that offset [m / sqrt(s)]
  double offset_per_motion = 1e-5;       // offset variance gained per metre of motor travel [m]
  double max_offset = 0.006;             // |effective - motor| bound per tendon [m]
  double mismatch_tolerance = 0.005;     // tracked vs model tip beyond this is a disagreement [m]
  double mismatch_time = 0.5;            // disagreement this long latches "model mismatch" [s]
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
  PlantModelConfig plant_model;
  EstimationConfig estimation;
  // One route per tendon (3 per segment, segment order) from the file's `routing` block; empty:
  // the default routing (RoutingOrDefault in core/model/tendon_routing.h).
  std::vector<TendonRoute> routing;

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
