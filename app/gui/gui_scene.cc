#include "app/gui/gui_scene.h"

#include <imgui.h>

#include <cmath>

namespace tendril::app {
namespace {

// Points along the target's path for drawing (line, circle), world [m].
std::vector<Vec3> TargetPath(const TargetMotion& m) {
  std::vector<Vec3> pts;
  if (m.mode == TargetMode::kLine) {
    pts = {m.position, m.end};
  } else if (m.mode == TargetMode::kCircle && m.radius > 0 && m.speed > 0) {
    const double period = 2 * M_PI * m.radius / m.speed;
    for (int i = 0; i <= 64; ++i) pts.push_back(m.At(period * i / 64.0));
  }
  return pts;
}

render::Color Highlight(const render::Color& c, float amount) {
  render::Color out = c;
  for (int i = 0; i < 3; ++i) out[i] = c[i] + (1.0f - c[i]) * amount;
  return out;
}

const render::Color kSelected(0.98f, 0.8f, 0.1f, 1.0f);

}  // namespace

void AddSnapshotGuide(const GuideView& g, SceneInputs* in) {
  if (!g.following) return;
  in->guide_tip_curve.assign(g.tip_curve.begin(), g.tip_curve.begin() + g.tip_points);
  in->guide_ghosts.assign(g.ghost_q.begin(), g.ghost_q.begin() + g.ghosts);
}

SceneStyle GuiSceneStyle(const VisToggles& vis) {
  SceneStyle style;
  style.tendons = vis.tendons;
  style.psps = vis.psps;
  style.slice = vis.slice;
  // Rebuilt and uploaded every frame: 40 x 40 nodes keep the colour smooth at a third of the
  // default's vertices (the slice is the costliest layer on llvmpipe).
  style.slice_resolution = 40;
  return style;
}

void ApplyToggles(const VisToggles& vis, render::Scene* scene) {
  if (!vis.slice_arrows) scene->slice.arrows.clear();
  scene->show_ground = vis.ground;
  scene->show_axes = vis.axes;
  if (!vis.shells) {
    for (render::SceneObstacle& o : scene->obstacles) o.influence_radius = 0;
    for (render::SceneMesh& m : scene->meshes) m.influence_radius = 0;
    for (render::SceneCapsule& c : scene->capsules) c.influence_radius = 0;
  }
}

SceneInputs GuiSceneInputs(const Snapshot& s, const WorldEdit& world, const VisToggles& vis) {
  SceneInputs in;
  in.obstacles = world.obstacles;
  in.has_target = true;
  in.target = world.target_now;
  if (vis.target_path) in.target_path = TargetPath(world.target);
  in.params = s.params;
  // The planner's own PSPs and repulsive velocities (eq. 8) of this snapshot.
  for (const PspDiagnostics& p : s.psps) in.psps.push_back({p.segment, p.position, p.v_rep});
  if (vis.guide_path) AddSnapshotGuide(s.guide, &in);
  return in;
}

render::Scene BuildGuiScene(const Snapshot& s, const WorldEdit& world, const VisToggles& vis,
                            const Interaction& interaction) {
  render::Scene scene =
      BuildScene(s.scenario->robot, s.q, GuiSceneInputs(s, world, vis), GuiSceneStyle(vis));
  ApplyToggles(vis, &scene);

  // Highlights: hovered objects lighter, the selection in amber.
  const PickId hover = interaction.hover(), sel = interaction.selected();
  // Every part of an obstacle (a point set's points, a mesh) by the world obstacle it draws.
  auto highlight = [&](int owner, render::Color* color) {
    if (owner < 0) return;
    const PickId id = ObstaclePick(world, owner);
    if (id == sel) {
      *color = kSelected;
    } else if (id == hover) {
      *color = Highlight(*color, 0.45f);
    }
  };
  for (render::SceneObstacle& o : scene.obstacles) highlight(o.owner, &o.color);
  for (render::SceneMesh& m : scene.meshes) highlight(m.owner, &m.color);
  for (render::SceneCapsule& c : scene.capsules) highlight(c.owner, &c.color);
  const PickId target{PickKind::kTarget, 0};
  if (target == sel) {
    scene.target_color = kSelected;
  } else if (target == hover) {
    scene.target_color = Highlight(scene.target_color, 0.5f);
  }
  return scene;
}

void DrawEstimateGhost(const ViewProjection& vp, const Snapshot& s) {
  // Over the scene (the backbone runs inside the drawn body, which would hide it in depth).
  if (s.estimated_backbone.size() < 2) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImU32 color = IM_COL32(25, 165, 240, 220);
  std::optional<Vec2> prev = ProjectToPixel(vp, s.estimated_backbone[0]);
  for (size_t i = 1; i < s.estimated_backbone.size(); ++i) {
    const std::optional<Vec2> next = ProjectToPixel(vp, s.estimated_backbone[i]);
    if (prev && next) {
      dl->AddLine(ImVec2(prev->x(), prev->y()), ImVec2(next->x(), next->y()), color, 2.0f);
    }
    prev = next;
  }
}

void DrawOverlay(const ViewProjection& vp, const WorldEdit& world, const VisToggles& vis,
                 const Interaction& interaction) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  // Hover outline: a circle of the object's projected radius.
  const PickId hover = interaction.hover();
  if (hover.kind != PickKind::kNone && hover != interaction.selected()) {
    const Vec3 c = Interaction::CenterOf(world, hover);
    const double r = hover.kind == PickKind::kObstacle
                         ? Interaction::PickBall(world.obstacles[hover.index]).radius
                         : world.target_pick_radius;
    if (const std::optional<Vec2> px = ProjectToPixel(vp, c)) {
      const float rp = static_cast<float>(r / WorldPerPixel(vp, c)) + 3.0f;
      dl->AddCircle(ImVec2(px->x(), px->y()), rp, IM_COL32(255, 255, 255, 200), 32, 2.0f);
    }
  }
  // Axis handles of the selection: x red, y green, z blue; the hot one thicker and brighter.
  const PickId sel = interaction.selected();
  if (!vis.handles || sel.kind == PickKind::kNone) return;
  const Vec3 c = Interaction::CenterOf(world, sel);
  const std::optional<Vec2> pc = ProjectToPixel(vp, c);
  if (!pc) return;
  const double len = interaction.HandleLength(vp, c);
  const ImU32 colors[3] = {IM_COL32(230, 50, 50, 255), IM_COL32(40, 200, 60, 255),
                           IM_COL32(50, 110, 240, 255)};
  for (int a = 0; a < 3; ++a) {
    const std::optional<Vec2> pe = ProjectToPixel(vp, c + len * Vec3::Unit(a));
    if (!pe) continue;
    const bool hot = interaction.hot_handle() == a;
    const ImVec2 p0(pc->x(), pc->y()), p1(pe->x(), pe->y());
    dl->AddLine(p0, p1, hot ? IM_COL32(255, 255, 160, 255) : colors[a], hot ? 5.0f : 3.0f);
    dl->AddCircleFilled(p1, hot ? 7.0f : 5.0f, colors[a]);
    const char* names[3] = {"x", "y", "z"};
    dl->AddText(ImVec2(p1.x + 6, p1.y - 6), colors[a], names[a]);
  }
}

render::Camera GuiHomeCamera(const Snapshot& s, const WorldEdit& world, const VisToggles& vis) {
  const SceneInputs in = GuiSceneInputs(s, world, vis);
  render::Camera cam = FrameCamera(s.scenario->robot, s.q, in);
  const SceneStyle style = GuiSceneStyle(vis);
  if (style.slice == SlicePlane::kNone || !in.has_target) return cam;
  // FrameCamera fits a ball around cam.target; the slice (a square of half side h around the
  // target, as BuildScene draws it) lies in the ball of radius h sqrt(2) around the target. The
  // view is framed on the smallest ball holding both.
  const double fit = 1.12 / std::sin(0.5 * cam.fov_y);
  const double r = cam.distance / fit;
  const double h =
      style.slice_half_size > 0 ? style.slice_half_size : 0.45 * s.scenario->robot.NominalLength();
  const double rs = h * std::sqrt(2.0);
  const Vec3 c = cam.target;
  const Vec3 d = in.target - c;
  const double gap = d.norm();
  if (gap + rs <= r) return cam;  // already inside
  if (gap + r <= rs) {
    cam.target = in.target;
    cam.distance = fit * rs;
    return cam;
  }
  const double radius = 0.5 * (gap + r + rs);
  const Vec3 center = c + (radius - r) / gap * d;
  cam.target = center;
  cam.distance = fit * radius;
  return cam;
}

}  // namespace tendril::app
