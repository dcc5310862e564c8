#include "app/gui/session_record.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/base/json_writer.h"
#include "core/loop/run_metrics.h"

namespace tendril::app {
namespace {

const char* KindName(PickKind k) {
  return k == PickKind::kTarget ? "target" : k == PickKind::kObstacle ? "obstacle" : "none";
}

const char* ModeName(DragMode m) {
  switch (m) {
    case DragMode::kViewPlane:
      return "view-plane";
    case DragMode::kAxisX:
      return "axis-x";
    case DragMode::kAxisY:
      return "axis-y";
    case DragMode::kAxisZ:
      return "axis-z";
    case DragMode::kDepth:
      return "depth";
  }
  return "?";
}

void Matrix(JsonWriter& w, const std::string& key, const Mat4& m) {
  // Row-major 16 values.
  w.Key(key).BeginArray();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) w.Value(m(r, c));
  w.EndArray();
}

void Pixel(JsonWriter& w, const ViewProjection& vp, const Vec3& p) {
  const std::optional<Vec2> px = ProjectToPixel(vp, p);
  w.Key("pixel");
  if (px) {
    w.Vector(*px, 2);
  } else {
    w.Null();
  }
}

}  // namespace

// Camera matrices and eye, so a test can turn positions into the pixels it clicks.
void WriteViewJson(JsonWriter& w, const ViewProjection& vp) {
  w.Key("view").BeginObject();
  w.Field("width", vp.width).Field("height", vp.height);
  Matrix(w, "view", vp.view);
  Matrix(w, "projection", vp.projection);
  w.Key("eye").Vector(EyePosition(vp), 3);
  w.EndObject();
}

namespace {

// Obstacles and target with their pixels, the arm and the planner's view of it.
void WriteWorldAndArm(JsonWriter& w, const SessionRecord& rec) {
  const Snapshot& s = *rec.snapshot;
  w.Key("obstacles").BeginArray();
  for (size_t b = 0; b < s.obstacles.size(); ++b) {
    const WorldObstacle& o = s.obstacles[b];
    w.BeginObject();
    w.Field("id", o.id);  // stable (docs/ARCHITECTURE.md, The obstacle table)
    w.Field("kind", ObstacleKindName(o.kind()));
    w.Key("center").Vector(o.center, 3);
    if (const double* radius = RadiusOf(o.shape)) w.Field("radius", *radius);  // if it has one
    // The ball it is picked and dragged by (Interaction::PickBall), for a test's clicks.
    const Obstacle ball = Interaction::PickBall(o);
    w.Key("pick_center").Vector(ball.center, 3);
    w.Field("pick_radius", ball.radius);
    w.Key("velocity").Vector(o.velocity, 3);
    w.Key("rpy").Vector(o.rpy, 3);
    w.Field("scale", MeshScaleOf(o));
    Pixel(w, rec.view, o.center);
    // Not yet measured (NaN, for a few milliseconds after an add): left out.
    if (b < s.obstacle_clearance.size() && !std::isnan(s.obstacle_clearance[b])) {
      w.Field("clearance_m", s.obstacle_clearance[b]);
    }
    w.EndObject();
  }
  w.EndArray();
  w.Key("target").BeginObject();
  w.Key("position").Vector(s.target, 3);
  w.Field("mode", TargetModeName(s.target_motion.mode));
  Pixel(w, rec.view, s.target);
  w.EndObject();
  w.Key("tip").Vector(s.tip, 3);
  w.Key("q").Vector(s.q, static_cast<int>(s.q.size()));
  // null, not the "none yet" value, where no clearance was measured.
  w.Field("tip_error_m", s.tip_error).Key("min_clearance_m");
  s.min_clearance < RunMetrics::kNotMeasured ? w.Value(s.min_clearance) : w.Null();
  w.Key("run_min_clearance_m");
  s.run_min_clearance < RunMetrics::kNotMeasured ? w.Value(s.run_min_clearance) : w.Null();
  w.Field("collisions", s.collisions);
  w.Field("active_repulsions", s.active_repulsions).Field("w", s.w);
  w.Key("estimate").BeginObject();
  w.Field("mode", s.estimate.mode);
  w.Key("innovation").Vector(s.estimate.innovation, 3);
  w.Field("sigma", s.estimate.sigma).Field("disagreement", s.estimate.disagreement);
  w.EndObject();
  // The global guide (docs/CONVENTIONS.md, Global guide: in the loop), as the Metrics panel.
  w.Key("guide").BeginObject();
  w.Field("active", s.guide.active).Field("planning", s.guide.planning);
  w.Field("following", s.guide.following).Field("plans", s.guide.plans);
  w.Field("failures", s.guide.failures).Field("last_plan_ms", s.guide.last_plan_ms);
  w.Field("message", std::string(s.guide.message));
  w.Field("tip_points", s.guide.tip_points).Field("ghosts", s.guide.ghosts);
  w.EndObject();
  w.Key("psp_repulsion_max_mps");
  double vmax = 0;
  for (const PspDiagnostics& p : s.psps) vmax = std::max(vmax, p.v_rep.norm());
  w.Value(vmax);
}

// Every finished drag: where it was pressed and dropped, in pixels and in the world.
void WriteDrops(JsonWriter& w, const SessionRecord& rec) {
  w.Key("drops").BeginArray();
  for (const RecordedDrop& d : rec.drops) {
    w.BeginObject();
    w.Field("kind", KindName(d.drop.what.kind)).Field("index", d.drop.what.index);
    w.Field("obstacle_id", d.drop.what.id);  // -1: the target, or a new obstacle
    w.Field("mode", ModeName(d.drop.mode)).Field("time_s", d.time_s);
    w.Key("press_pixel").Vector(d.drop.press_pixel, 2);
    w.Key("drop_pixel").Vector(d.drop.drop_pixel, 2);
    w.Key("start").Vector(d.drop.start, 3);
    w.Key("center").Vector(d.drop.center, 3);
    w.EndObject();
  }
  w.EndArray();
}

// Planner loop timing and UI frame times.
void WriteTiming(JsonWriter& w, const SessionRecord& rec) {
  const Snapshot& s = *rec.snapshot;
  w.Key("planner").BeginObject();
  w.Field("rate_hz", s.timing.rate_hz).Field("achieved_hz", s.timing.achieved_hz);
  w.Field("cycle_us", s.timing.cycle_us).Field("cycle_p99_us", s.timing.cycle_p99_us);
  w.Field("period_error_p50_us", s.timing.period_error_p50_us);
  w.Field("period_error_p99_us", s.timing.period_error_p99_us);
  w.Field("period_error_max_us", s.timing.period_error_max_us);
  w.Field("period_error_max_loop", s.timing.period_error_max_loop);
  w.Field("overruns", s.timing.overruns).Field("loops", s.timing.loops);
  w.Field("realtime", s.timing.realtime).Field("memory_locked", s.timing.memory_locked);
  w.Field("lock_misses", s.timing.lock_misses);
  w.EndObject();
  w.Key("frames").BeginObject();
  w.Field("count", rec.frames)
      .Field("mean_ms", rec.frame_ms_mean)
      .Field("p50_ms", rec.frame_ms_p50);
  w.Field("p99_ms", rec.frame_ms_p99).Field("max_ms", rec.frame_ms_max);
  w.Field("work_mean_ms", rec.work_ms_mean).Field("work_p99_ms", rec.work_ms_p99);
  w.Field("scene_mean_ms", rec.scene_ms_mean).Field("swap_mean_ms", rec.swap_ms_mean);
  w.EndObject();
}

// The session's events and the screenshots taken.
void WriteEventsAndScreenshots(JsonWriter& w, const SessionRecord& rec) {
  const Snapshot& s = *rec.snapshot;
  w.Key("events").BeginArray();
  for (const LoggedEvent& e : s.events) {
    w.BeginObject().Field("name", e.name()).Field("detail", e.detail).Field("time_s", e.time_s);
    w.EndObject();
  }
  w.EndArray();
  // The recording (docs/CONVENTIONS.md, Recordings: failures): its file, and what the banner
  // says once it failed ("" while it records).
  w.Field("recording_path", std::string(s.recording_path));
  w.Field("recording_failure", std::string(s.recording_failure));
  w.Key("screenshots").BeginArray();
  for (const std::string& f : rec.screenshots) w.Value(f);
  w.EndArray();
  w.Key("widgets").BeginObject();
  for (const auto& [name, r] : rec.widgets) {
    w.Key(name).BeginArray();
    for (float v : r) w.Value(static_cast<double>(v));
    w.EndArray();
  }
  w.EndObject();
  w.Key("widget_panels").BeginObject();
  for (const auto& [name, panel] : rec.widget_panels) w.Field(name, panel);
  w.EndObject();
  w.Key("panels").BeginObject();
  for (const auto& [name, p] : rec.panels) {
    w.Key(name).BeginObject();
    w.Key("rect").BeginArray();
    for (float v : p.rect) w.Value(static_cast<double>(v));
    w.EndArray();
    w.Key("visible").BeginArray();
    for (float v : p.visible) w.Value(static_cast<double>(v));
    w.EndArray();
    w.Field("scrolls", p.scrolls);
    w.EndObject();
  }
  w.EndObject();
  w.Field("scenario_choice", rec.scenario_choice);
  w.Field("panel_error", rec.panel_error);
}

// The device links' budget and why the system holds, as the Plant panel shows them
// (docs/DEVICES.md, Timing).
void WriteLinkAndHold(JsonWriter& w, const SessionRecord& rec) {
  const Snapshot& s = *rec.snapshot;
  w.Key("link").BeginObject();
  WriteLinkStatsFields(w, s.link);
  w.Field("tracker_frame_age_ms", s.link.tracker_age_ms);  // the name sessions had first
  w.EndObject();
  w.Key("hold").BeginObject();
  w.Field("fault", std::string(HoldCauseName(s.hold.cause)))
      .Field("detail", std::string(s.hold.detail));
  w.Field("detected_s", s.hold.detected_s);
  w.Field("rearm_hint", std::string(s.holding ? RearmHint(s.hold.cause) : ""));
  w.EndObject();
}

}  // namespace

// The teleop devices as the Input panel shows them (docs/TELEOP.md).
void WriteTeleop(JsonWriter& w, const SessionRecord& rec) {
  if (!rec.teleop) return;
  const TeleopView& t = *rec.teleop;
  w.Key("teleop").BeginObject();
  w.Key("spacemouse").BeginObject();
  w.Field("connected", t.spacemouse_connected).Field("device", t.spacemouse_device);
  w.Field("status", t.spacemouse_status).Field("engaged", t.spacemouse_engaged);
  w.Field("state", std::string(teleop::ChannelStateName(t.spacemouse_state)));
  w.Key("axes").Vector(t.spacemouse_axes, 3);
  w.EndObject();
  w.Key("gamepad").BeginObject();
  w.Field("name", t.gamepad).Field("engaged", t.gamepad_engaged);
  w.Field("state", std::string(teleop::ChannelStateName(t.gamepad_state)));
  w.EndObject();
  w.Field("jog_state", std::string(teleop::ChannelStateName(t.jog_state)));
  w.Field("at_limit", t.at_limit).Field("bound_radius", t.bound_radius);
  w.Key("bound_center").Vector(t.bound_center, 3);
  w.EndObject();
}

// The network interface as the Interface panel shows it (docs/INTERFACE.md, The GUI).
void WriteInterface(JsonWriter& w, const SessionRecord& rec) {
  if (!rec.interface) return;
  const InterfaceStatus& st = *rec.interface;
  w.Key("interface").BeginObject();
  w.Field("address", st.address).Field("curve", st.curve).Field("clients_seen", st.clients_seen);
  w.Field("commands", st.commands).Field("errors", st.errors);
  w.Field("publications", st.publications).Field("commands_per_s", st.commands_per_s);
  w.Field("last_command_age_s", st.last_command_age_s).Field("twist_active", st.twist_active);
  w.Field("watchdog_stops", st.watchdog_stops);
  w.Key("last_errors").BeginArray();
  for (const std::string& e : st.last_errors) w.Value(e);
  w.EndArray();
  w.EndObject();
}

bool WriteSessionRecord(const std::string& path, const SessionRecord& rec, std::string* error) {
  const Snapshot& s = *rec.snapshot;
  std::ostringstream os;
  JsonWriter w(os, true);
  w.BeginObject();
  w.Field("scenario", s.scenario->name).Field("time_s", s.time_s).Field("cycle", s.cycle);
  w.Field("paused", s.paused).Field("holding", s.holding).Field("gl", rec.gl);
  w.Field("plant", s.plant).Field("plant_devices", s.plant_devices);
  WriteViewJson(w, rec.view);
  WriteWorldAndArm(w, rec);
  WriteDrops(w, rec);
  WriteTiming(w, rec);
  WriteLinkAndHold(w, rec);
  WriteEventsAndScreenshots(w, rec);
  WriteTeleop(w, rec);
  WriteInterface(w, rec);
  w.EndObject();
  os << "\n";

  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << os.str();
    if (!f) {
      *error = tmp + ": cannot write";
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = path + ": cannot rename " + tmp;
    return false;
  }
  return true;
}

}  // namespace tendril::app
