// A context-agnostic, plain-data description of one frame: everything the renderer draws, in
// world coordinates (z up) and SI units. Built by app/scene_builder from a planner snapshot.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/base/types.h"

namespace tendril::render {

using Color = Eigen::Vector4f;  // linear RGBA in [0, 1]

// One arm segment: a shaded tube along its sampled backbone.
struct SceneSegment {
  std::vector<Vec3> backbone;   // sample points, segment base first [m, world]
  double body_radius = 0.0134;  // tube radius [m]
  Color color{0.85f, 0.45f, 0.15f, 1.0f};
};

// A ring around the backbone (segment ends); z of `pose` is the backbone tangent.
struct SceneRing {
  Iso3 pose = Iso3::Identity();
  double radius = 0.015;  // outer radius [m]
  Color color{0.2f, 0.2f, 0.22f, 1.0f};
};

struct ScenePolyline {
  std::vector<Vec3> points;  // [m, world]
  Color color{0.1f, 0.1f, 0.1f, 1.0f};
};

// A polyline drawn as a shaded tube (a GL 3.3 core line is one pixel wide at any zoom): the
// global guide's planned tip path and its ghost arms. Drawn translucent when color's alpha < 1
// (after the opaque scene, without writing depth), opaque otherwise.
struct SceneTubePath {
  std::vector<Vec3> points;    // [m, world]
  double radius = 0.0015;      // tube radius [m]
  double end_ball_radius = 0;  // a ball at the last point (0: none) [m]
  Color color{0.55f, 0.2f, 0.85f, 1.0f};
};

// An arrow from `origin` to `origin + vector` (both world [m]; builders scale velocities).
struct SceneArrow {
  Vec3 origin = Vec3::Zero();
  Vec3 vector = Vec3::Zero();
  Color color{0.1f, 0.1f, 0.1f, 1.0f};
};

// A spherical obstacle (the planning proxy), optionally drawn as a mesh scaled to the sphere.
struct SceneObstacle {
  Vec3 center = Vec3::Zero();   // [m, world]
  double radius = 0.01;         // [m]
  std::string mesh_path;        // empty: draw the sphere
  double influence_radius = 0;  // rho0: translucent shell at radius + rho0; 0 hides it [m]
  Color color{0.75f, 0.12f, 0.12f, 1.0f};
  Color shell_color{0.9f, 0.4f, 0.3f, 0.18f};
  int owner = -1;  // the caller's id of what this draws (the app: its world obstacle), -1 none
  // One of a set of balls (a point set's points): their shells are drawn as the one surface of
  // their union (one translucent layer), not as overlapping shells.
  bool shell_union = false;
};

// A capsule obstacle: the segment from a to b swept by a ball of `radius`.
struct SceneCapsule {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // [m, world]
  double radius = 0.01;                     // [m]
  double influence_radius = 0;  // rho0: translucent capsule of radius + rho0; 0 hides it [m]
  Color color{0.75f, 0.12f, 0.12f, 1.0f};
  Color shell_color{0.9f, 0.4f, 0.3f, 0.18f};
  int owner = -1;  // as SceneObstacle::owner
};

// A mesh from assets/ placed in the world (base plate, motor housing, environment).
struct SceneMesh {
  std::string path;  // OBJ or any format assimp reads; "" draws the fallback box
  Iso3 pose = Iso3::Identity();
  Color color{0.6f, 0.62f, 0.65f, 1.0f};
  // Drawn when the mesh is missing or corrupt: a box of this size centred at pose [m].
  Vec3 fallback_box{0.1, 0.1, 0.02};
  int owner = -1;  // the caller's id of what this draws (the app: its world obstacle), -1 none
  Vec3 scale = Vec3::Ones();    // the file's units to metres, per axis (not the fallback box)
  double influence_radius = 0;  // rho0: translucent surface offset by it; 0 hides it [m]
  Color shell_color{0.9f, 0.4f, 0.3f, 0.18f};
  // It encloses the arm (a tube around it): the half nearer the camera is drawn translucent
  // (cut away), so that the arm inside stays visible.
  bool cut_away = false;
};

// A backbone point that feels the obstacles, and its repulsive velocity (drawn as an arrow).
struct ScenePsp {
  Vec3 position = Vec3::Zero();  // on the backbone [m, world]
  double radius = 0.015;         // marker bead, a little wider than the body [m]
  SceneArrow repulsion;          // zero vector: no arrow
};

// A planar slice of the potential field: U sampled on an nu x nv grid and velocity arrows.
struct FieldSlice {
  bool visible = false;
  Iso3 pose = Iso3::Identity();  // plane frame: centre at origin, plane spanned by x and y
  double half_u = 0.2;           // half extent along the plane's x [m]
  double half_v = 0.2;           // half extent along the plane's y [m]
  int nu = 0;                    // grid nodes along x
  int nv = 0;                    // grid nodes along y
  std::vector<float> value;      // nu*nv scalars, index iv*nu + iu (e.g. log10 U)
  float value_min = 0;           // value at the bottom of the colour legend
  float value_max = 1;           // value at the top of the colour legend
  float alpha = 0.6f;
  std::vector<SceneArrow> arrows;  // commanded workspace velocity on a coarser grid
  // Pixels at the right and the bottom of the frame that windows cover: the colour legend stays
  // in the rest (the GUI's Metrics window, the replay's timeline).
  int legend_inset_right = 0;
  int legend_inset_bottom = 0;
};

struct Scene {
  Iso3 base_pose = Iso3::Identity();  // arm base frame in world
  std::vector<SceneMesh> meshes;      // base plate, motor housing, environment
  std::vector<SceneSegment> segments;
  std::vector<SceneRing> rings;
  std::vector<ScenePolyline> tendons;  // optional tendon paths
  std::vector<SceneObstacle> obstacles;
  std::vector<SceneCapsule> capsules;
  bool has_target = false;
  Vec3 target = Vec3::Zero();
  double target_radius = 0.006;
  Color target_color{0.1f, 0.75f, 0.2f, 1.0f};
  ScenePolyline target_path;
  std::vector<SceneTubePath> tube_paths;  // the guide's path and ghost arms
  std::vector<ScenePsp> psps;
  FieldSlice slice;
  bool show_ground = true;
  double ground_height = -0.1;      // world z of the ground grid [m]
  double ground_half_extent = 0.5;  // [m]
  double ground_spacing = 0.05;     // [m]
  bool show_axes = true;
  double axes_length = 0.08;  // [m]
  Color background{0.93f, 0.94f, 0.96f, 1.0f};
};

}  // namespace tendril::render
