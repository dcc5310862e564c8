// The live world (docs/ARCHITECTURE.md, Data flow of a cycle): the obstacles and the target and
// their motion, on the simulation's clock. Built from a Scenario (which stays what was loaded),
// edited between cycles by whoever owns the simulation (the worker applies the operator's
// edits), and written back to a Scenario to save what is on screen. Advance(t) fills the
// planner's spheres into a preallocated array and keeps a GeometryScene of the other kinds in
// step (docs/ARCHITECTURE.md, Distances): no allocation per cycle unless an edit added
// obstacles beyond the reserve (adding or removing one rebuilds the scene, outside the cycle).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/geometry/geometry_scene.h"
#include "core/planner/planner.h"
#include "core/world/obstacle.h"
#include "core/world/scenario.h"

namespace tendril {

// A GeometryScene of the non-sphere obstacles of `obstacles` where they are at time t [s],
// committed (allocates; for a planner outside the cycle, e.g. the global guide's clearance).
// Scene ids count those obstacles in order. Null if there are none.
std::unique_ptr<GeometryScene> SceneOfObstacles(const std::vector<WorldObstacle>& obstacles,
                                                double t);

// Gives each obstacle of `obstacles` without an id, or with one an earlier one has, the next
// free id from *next_id (raised above every id there): scenario obstacles without ids get 0,
// 1, ... in file order (docs/ARCHITECTURE.md, The obstacle table).
void AssignObstacleIds(std::vector<WorldObstacle>* obstacles, int* next_id);

class World {
 public:
  World();
  // The scenario's obstacles and target, its t = 0 being the world's.
  explicit World(const Scenario& scenario);
  World(const World& other);
  World& operator=(const World& other);
  ~World();

  // The planner's input at time t [s]: the spheres, the scene of the other kinds and the
  // target. Obstacles the plant measures itself (`measured`, world frame [m]) replace the
  // centres of the first sphere obstacles: measured[k] is spheres()[k] (num_measured() of them).
  void Advance(double t, const Vec3* measured = nullptr, int num_measured = 0);
  // The sphere obstacles in obstacle order, as of the last Advance (the paper's planning input).
  const std::vector<Obstacle>& spheres() const { return spheres_; }
  // How many of spheres() the last Advance took from the plant's measurements (the first ones).
  int num_measured() const { return num_measured_; }
  // The obstacles of every other kind, as of the last Advance; null if there are none.
  const GeometryScene* scene() const { return scene_count_ > 0 ? scene_.get() : nullptr; }
  // The world obstacle of scene obstacle `id`.
  int SceneObstacle(int id) const { return scene_owner_[id]; }
  // The stable id of each scene obstacle, by scene id (the planner's PlannerInput::scene_ids).
  const std::vector<int>& scene_ids() const { return scene_stable_id_; }
  const Vec3& target() const { return target_; }  // as of the last Advance
  double time() const { return advanced_to_; }    // t of the last Advance [s] (0 before)

  // Any time, without advancing.
  Vec3 TargetAt(double t) const { return target_motion_.At(t); }
  const TargetSpec& target_motion() const { return target_motion_; }
  int num_obstacles() const { return static_cast<int>(obstacles_.size()); }
  const std::vector<WorldObstacle>& obstacles() const { return obstacles_; }
  // The index in obstacles() of the obstacle whose stable id is `id`; -1 if there is none.
  // Ids are unique within the world, kept by every edit, and never reused by Add.
  int IndexOf(int id) const;
  // The index of the (first) obstacle named `name`; -1 if none is (or `name` is "").
  int FindByName(const std::string& name) const;
  // Obstacle i described at time t (center = where it is then).
  WorldObstacle ObstacleAt(int i, double t) const { return obstacles_[i].AsOf(t); }

  // Edits, between cycles; `now` is the simulation's time [s]. Indices must be valid.
  // Puts obstacle i at `position` now; it moves on from there with its velocity.
  void Move(int i, const Vec3& position, double now);
  // Obstacle i keeps its position now and moves on at `velocity` (zero: static).
  void SetVelocity(int i, const Vec3& velocity, double now);
  // Holds obstacle i where it is now (a drag), or lets it move on from there (the drop).
  void SetDragged(int i, bool dragged, double now);
  // Obstacle i's radius, if its kind has one (a sphere, a capsule, a point set's points).
  void SetRadius(int i, double radius);
  // Obstacle i's drawing mesh, if it is a sphere ("" for the ball).
  void SetDrawMesh(int i, const std::string& draw_mesh);
  // Adds `obstacle` as described (at its own `time`); returns its index. It keeps its id if it
  // has one no other obstacle has (a recorded or restored obstacle), else gets a new one, and
  // its name unless another obstacle has that name.
  int Add(const WorldObstacle& obstacle);
  void Remove(int i);
  // Obstacle i becomes `obstacle` (another kind or shape), keeping its id and place, and its
  // name unless `obstacle` has one.
  void Replace(int i, const WorldObstacle& obstacle);
  // The target follows `motion` on the world's clock (a scenario's own target motion).
  void SetTarget(const TargetSpec& motion) { target_motion_ = motion; }
  // The target stays at `position`.
  void SetTargetPosition(const Vec3& position);

  // A scenario whose world at t = 0 is this world at time t (re-referenced: t becomes 0; the
  // obstacles keep their ids); the rest comes from `base`. Saving what is on screen uses t = now, a
  // reset t = 0.
  Scenario ToScenario(const Scenario& base, double t) const;

 private:
  friend std::unique_ptr<GeometryScene> SceneOfObstacles(const std::vector<WorldObstacle>&, double);
  void Reserve();
  // Rebuilds the scene from obstacles_ (allocates: construction, Add, Remove).
  void BuildScene();
  // Moves scene obstacle `id` (world obstacle i) to where it is at time t.
  void PlaceInScene(int i, int id, double t);
  // Places the unplaced scene obstacles (all after an edit) and, with `moving`, those that move
  // at a constant velocity, at time t; commits when one moved.
  void PlaceSceneObstacles(double t, bool moving);

  std::vector<WorldObstacle> obstacles_;
  TargetSpec target_motion_;
  std::vector<Obstacle> spheres_;  // capacity kept above obstacles_.size()
  Vec3 target_ = Vec3::Zero();
  double advanced_to_ = 0;
  std::unique_ptr<GeometryScene> scene_;
  int scene_count_ = 0;
  std::vector<int> scene_id_;         // per obstacle: its scene id, -1 for a sphere
  std::vector<int> scene_owner_;      // per scene id: the obstacle
  std::vector<int> scene_stable_id_;  // per scene id: the obstacle's stable id
  std::vector<Vec3> point_buffer_;    // a point set moved into the world frame
  bool scene_placed_ = false;         // every scene obstacle placed since the last edit
  int next_id_ = 0;                   // above every id given so far
  int num_measured_ = 0;
};

}  // namespace tendril
