// Mouse and keyboard interaction with the 3-D world: hover highlight, click to select the target
// or an obstacle, drag on a view-aligned plane, along axis handles (RViz interactive-marker
// style) or in depth (Shift), and arrow-key nudges. It edits the UI-side copy of the world
// (WorldEdit) and says when that copy must be sent to the planner; it never talks to the
// worker, the window or GL.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/gui/picking.h"
#include "app/worker/worker_types.h"

namespace tendril::app {

enum class PickKind { kNone, kTarget, kObstacle };

// What is picked. An obstacle is held by its stable id (docs/ARCHITECTURE.md, The obstacle
// table), so that deleting or adding another obstacle never moves a selection to another one;
// `index` is its row in the WorldEdit, renewed from the id by Interaction::Validate. A new
// obstacle the planner has not numbered yet (id -1) is held by its row until it has an id.
struct PickId {
  PickKind kind = PickKind::kNone;
  int index = 0;  // obstacle: its row in the WorldEdit (as of the last Validate)
  int id = -1;    // obstacle: its stable id; -1: by `index` (a new obstacle)
  // Two obstacle picks are the same obstacle: by id when both have one, else by row.
  bool operator==(const PickId& o) const {
    if (kind != o.kind) return false;
    if (kind != PickKind::kObstacle) return true;
    return id >= 0 && o.id >= 0 ? id == o.id : index == o.index;
  }
  bool operator!=(const PickId& o) const { return !(*this == o); }
};

// The editable world as the UI holds it between snapshots.
struct WorldEdit {
  std::vector<WorldObstacle> obstacles;
  TargetMotion target;                // mode and path; position is the path's anchor
  Vec3 target_now = Vec3::Zero();     // where the target is drawn [m]
  double target_pick_radius = 0.008;  // [m]
  Vec3 eye = Vec3(1, -1, 1);          // the camera, where new obstacles are put toward [m]
};

// The pick of obstacle row `index` of `world`, with its id.
PickId ObstaclePick(const WorldEdit& world, int index);

// The Controls panel's "Add obstacle" form: what kind, and its file and size.
struct NewObstacleSpec {
  ObstacleKind kind = ObstacleKind::kSphere;
  std::string file;                  // kMesh: a mesh file (assimp); kPointSet: .xyz or ASCII .ply
  double scale = 1;                  // kMesh: the file's units to metres
  double radius = 0.01;              // kSphere, kCapsule [m]
  double point_radius = 0.002;       // kPointSet: every point's radius [m]
  double length = 0.04;              // kCapsule: between the ends' centres, vertical [m]
  Vec3 size = Vec3::Constant(0.03);  // kBox: edge lengths [m]
};

// The obstacle the form describes, its file loaded (a path relative to the working directory,
// else to assets/), at the origin; nullopt with *error ("file:line: what is wrong", or which
// field is wrong) when the file is missing, empty or unreadable or a size is not positive.
std::optional<WorldObstacle> MakeNewObstacle(const NewObstacleSpec& spec, std::string* error);

// The largest mesh scale the panel accepts: the file's units to metres, a file in kilometres.
inline constexpr double kMaxMeshScale = 1e3;
// True if `scale` is a mesh scale the panel accepts (finite, > 0, at most kMaxMeshScale); else
// false with *error saying what it must be.
bool ValidMeshScale(double scale, std::string* error);
// The mesh obstacle `o` at another scale: its file loaded again at `scale`, the shape a scenario
// saved with it would load, so that the planner, the drawing and its rho0 band follow once the
// world is sent. False with *error (the scale's rule, or the file's "file:line: what is wrong")
// leaves *o as it was.
bool SetMeshScale(double scale, WorldObstacle* o, std::string* error);
// The same from the panel's text field: a number (surrounding blanks allowed), else *error.
bool SetMeshScaleFromText(const std::string& text, WorldObstacle* o, std::string* error);

// Puts a new obstacle in front of the arm: level with the middle of its last segment, toward
// `eye` (the camera; horizontally), with the ball around it `gap` [m] clear of the body of `s`.
void PlaceInFrontOfArm(const Snapshot& s, const Vec3& eye, double gap, WorldObstacle* o);

// What is on screen as a scenario (for "Save scenario"): the arm as it is in `s`, the target and
// obstacles where `world` has them now (with their velocities and the target's line), the live
// parameters; its t = 0 is the snapshot's time.
Scenario ScenarioOnScreen(const Snapshot& s, const WorldEdit& world);

// One finished drag, for the session record.
struct DropEvent {
  PickId what;
  Vec2 press_pixel = Vec2::Zero();
  Vec2 drop_pixel = Vec2::Zero();
  Vec3 start = Vec3::Zero();   // object centre at the press [m]
  Vec3 center = Vec3::Zero();  // object centre at the drop [m]
  DragMode mode = DragMode::kViewPlane;
};

// Mouse state of one frame, in viewport pixels.
struct MouseInput {
  Vec2 position = Vec2::Zero();
  bool left_pressed = false;  // went down this frame
  bool left_down = false;
  bool left_released = false;   // went up this frame
  bool over_ui = false;         // the panels own the mouse
  bool depth_modifier = false;  // Shift: drag in depth
};

class Interaction {
 public:
  // Handle length on screen [px] and pick tolerance [px].
  static constexpr double kHandlePixels = 70;
  static constexpr double kHandleTolerance = 7;

  // Processes one frame of mouse input. Returns true when `world` changed (send it). Sets
  // *consumed when the mouse acted on the world (so the camera must not move).
  bool Update(const ViewProjection& vp, const MouseInput& in, WorldEdit* world, bool* consumed);
  // Moves the selection by `delta` world metres; true when something moved.
  bool Nudge(const Vec3& delta, WorldEdit* world);
  void Select(PickId id) { selected_ = id; }
  // After obstacles were deleted or the world replaced: finds the selected and the hovered
  // obstacle again by id (a new one by its row, taking the id the planner gave it there) and
  // drops them when they are gone.
  void Validate(const WorldEdit& world);
  // Deletes the selected obstacle from `world` (the Del key, the panel's button); nothing is
  // selected after it. False when no obstacle is selected.
  bool DeleteSelected(WorldEdit* world);

  PickId hover() const { return hover_; }
  PickId selected() const { return selected_; }
  bool dragging() const { return drag_.active(); }
  int hot_handle() const { return hot_handle_; }  // handle under the mouse or dragged; -1 none
  // Handle length in world units for the selection at its depth [m].
  double HandleLength(const ViewProjection& vp, const Vec3& at) const;
  // Drops since the last call.
  std::vector<DropEvent> TakeDrops();

  // The ball an obstacle is picked, outlined and dragged by (its planning sphere: the sphere
  // itself, a ball around every other kind), world [m].
  static Obstacle PickBall(const WorldObstacle& o);
  // The point handles and drags refer to: an obstacle's pick ball centre, the target.
  static Vec3 CenterOf(const WorldEdit& world, PickId id);
  // Puts the object's CenterOf point at `center`: an obstacle is shifted by the difference.
  static void MoveTo(WorldEdit* world, PickId id, const Vec3& center);

 private:
  PickId PickAt(const ViewProjection& vp, const Vec2& pixel, const WorldEdit& world) const;

  PickId hover_;
  PickId selected_;
  int hot_handle_ = -1;
  DragController drag_;
  DropEvent current_;
  bool depth_ = false;
  std::vector<DropEvent> drops_;
};

}  // namespace tendril::app
