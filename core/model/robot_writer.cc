#include "core/model/robot_writer.h"

#include <cstdio>

namespace tendril {
namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

template <typename Array>
std::string List(const Array& a, size_t n) {
  std::string s = "[";
  for (size_t i = 0; i < n; ++i) s += (i ? ", " : "") + Num(a[i]);
  return s + "]";
}

void WriteRoutes(const std::vector<TendonRoute>& routes, const std::string& indent,
                 std::ostream& out) {
  for (size_t t = 0; t < routes.size(); ++t) {
    const TendonRoute& r = routes[t];
    const size_t passes = t / 3 + 1;
    out << indent << "- {angle: " << List(r.angle, passes)
        << ", distance: " << List(r.distance, passes) << ", zero_offset: " << Num(r.zero_offset)
        << ", slack: " << Num(r.slack) << "}  # segment " << t / 3 + 1 << " tendon " << t % 3 + 1
        << "\n";
  }
}

}  // namespace

void WriteRobotModel(const RobotModel& m, std::ostream& out, const std::string& trailer) {
  out << "name: " << m.name << "\nsegments:\n";
  for (const SegmentSpec& s : m.segments) {
    out << "  - {tendon_radius: " << Num(s.tendon_radius) << ", length: " << Num(s.normal_length)
        << ", max_strain: " << Num(s.max_strain) << ", tendon_offset: " << Num(s.tendon_offset)
        << ", body_radius: " << Num(s.body_radius) << "}\n";
  }
  out << "base:\n  pose: " << List(m.base_pose, 6) << "\n  locked: [";
  bool first = true;
  for (int i = 0; i < 6; ++i) {
    if (!m.base_locked[i]) continue;
    out << (first ? "" : ", ") << kBaseDofNames[i];
    first = false;
  }
  out << "]\nlimits:\n  tendon_speed: " << Num(m.limits.tendon_speed)
      << "\n  base_linear_speed: " << Num(m.limits.base_linear_speed)
      << "\n  base_angular_speed: " << Num(m.limits.base_angular_speed) << "\n";
  const DriveConfig& d = m.drives;
  out << "drives:\n  gear_ratio: " << Num(d.gear_ratio)
      << "\n  pulley_radius: " << Num(d.pulley_radius)
      << "\n  counts_per_turn: " << d.counts_per_turn << "\n  node_ids: [" << d.node_ids[0] << ", "
      << d.node_ids[1] << ", " << d.node_ids[2] << "]\n  baud: " << d.baud
      << "\n  max_accel: " << Num(d.max_accel) << "\n  reply_timeout: " << Num(d.reply_timeout)
      << "\n  stale_limit: " << Num(d.stale_limit) << "\n  max_missed: " << d.max_missed << "\n";
  const TrackerConfig& t = m.tracker;
  // to_base: R = Rz(yaw) Ry(pitch) Rx(roll) (robot_model.cc, ParseTracker).
  const Vec3 ypr = t.tracker_to_base.linear().eulerAngles(2, 1, 0);
  const Vec3 p = t.tracker_to_base.translation();
  out << "tracker:\n  baud: " << t.baud << "\n  to_base: {translation: " << List(p, 3) << ", rpy: ["
      << Num(ypr[2]) << ", " << Num(ypr[1]) << ", " << Num(ypr[0]) << "]}"
      << "\n  tip_tool: " << t.tip_tool << "\n  obstacle_tool: " << t.obstacle_tool
      << "\n  obstacle_radius: " << Num(t.obstacle_radius)
      << "\n  max_frame_age: " << Num(t.max_frame_age) << "\n  max_rms_mm: " << Num(t.max_rms_mm)
      << "\n  max_jump: " << Num(t.max_jump)
      << "\n  tip_marker_offset: " << Num(t.tip_marker_offset) << "\n";
  const PlantModelConfig& pm = m.plant_model;
  out << "plant_model:\n  tendon_stiffness: " << Num(pm.tendon_stiffness)
      << "\n  pretension: " << Num(pm.pretension) << "\n  slack: " << Num(pm.slack)
      << "\n  backlash: " << Num(pm.backlash)
      << "\n  bending_stiffness: " << Num(pm.bending_stiffness)
      << "\n  mass_per_length: " << Num(pm.mass_per_length)
      << "\n  gravity: " << List(pm.gravity, 3)
      << "\n  tracker_axis_noise: " << Num(pm.tracker_axis_noise) << "\n";
  if (!pm.routing.empty()) {
    out << "  routing:\n";
    WriteRoutes(pm.routing, "    ", out);
  }
  const EstimationConfig& e = m.estimation;
  out << "estimation:\n  homing_tolerance: " << Num(e.homing_tolerance)
      << "\n  homing_axis_tolerance: " << Num(e.homing_axis_tolerance)
      << "\n  homing_prior_sigma: " << Num(e.homing_prior_sigma)
      << "\n  tracker_sigma: " << Num(e.tracker_sigma) << "\n  axis_sigma: " << Num(e.axis_sigma)
      << "\n  offset_sigma: " << Num(e.offset_sigma) << "\n  offset_walk: " << Num(e.offset_walk)
      << "\n  offset_per_motion: " << Num(e.offset_per_motion)
      << "\n  max_offset: " << Num(e.max_offset)
      << "\n  mismatch_tolerance: " << Num(e.mismatch_tolerance)
      << "\n  mismatch_time: " << Num(e.mismatch_time) << "\n";
  if (!m.routing.empty()) {
    out << "# One entry per tendon: angle [rad] and distance [m] in each segment it passes,\n"
           "# zero offset and slack [m] (docs/CALIBRATION.md).\nrouting:\n";
    WriteRoutes(m.routing, "  ", out);
  }
  out << trailer;
}

}  // namespace tendril
