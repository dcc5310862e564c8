// Turns the latest snapshot plus the UI-side world into the renderer's Scene (with hover and
// selection highlights) and draws the 2-D overlay: axis handles of the selection and the hover
// outline, through ImGui's background draw list.
#pragma once

#include "app/gui/gui_panels.h"
#include "app/gui/interaction.h"
#include "app/gui/picking.h"
#include "app/scene/scene_builder.h"
#include "app/worker/worker_types.h"
#include "render/scene.h"

namespace tendril::app {

// The scene style and the toggles applied after building, shared by the GUI and its replay.
SceneStyle GuiSceneStyle(const VisToggles& vis);
void ApplyToggles(const VisToggles& vis, render::Scene* scene);

// The guide's path in effect of a snapshot (its tip curve and ghost arms), when it follows one.
void AddSnapshotGuide(const GuideView& g, SceneInputs* in);

SceneInputs GuiSceneInputs(const Snapshot& s, const WorldEdit& world, const VisToggles& vis);
// The home view: FrameCamera's (the arm at full length, every obstacle whole) widened so that
// the field slice through the target, when drawn, is in the picture too.
render::Camera GuiHomeCamera(const Snapshot& s, const WorldEdit& world, const VisToggles& vis);
render::Scene BuildGuiScene(const Snapshot& s, const WorldEdit& world, const VisToggles& vis,
                            const Interaction& interaction);
void DrawOverlay(const ViewProjection& vp, const WorldEdit& world, const VisToggles& vis,
                 const Interaction& interaction);
// The estimator's belief of the backbone (Snapshot::estimated_backbone), when the planner plans
// on one (docs/USER_GUIDE.md, Homing and the backbone observer): a blue ghost line over the arm.
void DrawEstimateGhost(const ViewProjection& vp, const Snapshot& s);

}  // namespace tendril::app
