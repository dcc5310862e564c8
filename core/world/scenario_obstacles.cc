#include "core/world/scenario_obstacles.h"

#include <algorithm>
#include <filesystem>
#include <utility>

#include "core/base/overloaded.h"
#include "core/world/obstacle_files.h"

namespace tendril {
namespace {

Vec3 ToVec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

// `name` relative to the directory of the scenario file `origin` if it is there, else as given;
// absolute, so that a recording's copy of the scenario finds it from anywhere.
std::string ResolveFile(const std::string& origin, const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(name);
  if (p.is_relative()) {
    const fs::path near = fs::path(origin).parent_path() / p;
    if (fs::exists(near, ec)) p = near;
  }
  return fs::exists(p, ec) ? fs::absolute(p, ec).lexically_normal().string() : name;
}

double NonNegative(const YamlReader& r, const YAML::Node& m, const std::string& key,
                   double fallback) {
  const double v = r.Number(m, key, fallback);
  if (v < 0) r.Fail(m[key], "'" + key + "' must be >= 0");
  return v;
}

// pose: [x, y, z, roll, pitch, yaw] [m, rad]; velocity [m/s].
void ParsePoseAndMotion(const YamlReader& r, const YAML::Node& o, WorldObstacle* ob) {
  if (const YAML::Node pose = o["pose"]) {
    const std::vector<double> v = r.Numbers(pose, "pose", 6);
    ob->center = Vec3(v[0], v[1], v[2]);
    ob->rpy = Vec3(v[3], v[4], v[5]);
  }
  ob->velocity = ToVec3(r.Vec3(o, "velocity", {0, 0, 0}));
}

WorldObstacle ParseSphere(const YamlReader& r, const YAML::Node& o) {
  r.CheckKeys(o, "obstacle", {"center", "radius", "velocity", "mesh", "name"});
  WorldObstacle ob;
  ob.center = ToVec3(r.Vec3(o, "center"));
  SphereShape sphere;
  sphere.radius = r.Number(o, "radius", sphere.radius);
  if (sphere.radius < 0) r.Fail(o["radius"], "obstacle 'radius' must be >= 0");
  ob.velocity = ToVec3(r.Vec3(o, "velocity", {0, 0, 0}));
  sphere.draw_mesh = r.String(o, "mesh", "");
  ob.shape = std::move(sphere);
  return ob;
}

WorldObstacle ParseMesh(const YamlReader& r, const YAML::Node& o) {
  r.CheckKeys(o, "mesh obstacle", {"mesh", "scale", "pose", "velocity", "name"});
  MeshShape mesh;
  mesh.scale = r.PositiveNumber(o, "scale", 1.0);
  WorldObstacle ob;
  ParsePoseAndMotion(r, o, &ob);
  const std::string name = r.String(o, "mesh");
  mesh.file = ResolveFile(r.file(), name);
  try {
    mesh.triangles = LoadTriangleMesh(mesh.file, mesh.scale);
  } catch (const std::exception& e) {
    r.Fail(o["mesh"], "mesh '" + name + "': " + e.what());
  }
  ob.shape = std::move(mesh);
  return ob;
}

WorldObstacle ParseBox(const YamlReader& r, const YAML::Node& o) {
  r.CheckKeys(o, "box obstacle", {"box", "pose", "velocity", "name"});
  const YAML::Node box = o["box"];
  r.CheckKeys(box, "box", {"size"}, "{size: [x, y, z]}");
  const Vec3 size = ToVec3(r.Vec3(box, "size"));
  if ((size.array() < 0).any()) r.Fail(box["size"], "box 'size' must be >= 0");
  WorldObstacle ob = WorldObstacle::Of(BoxShape{size});
  ParsePoseAndMotion(r, o, &ob);
  return ob;
}

WorldObstacle ParseCapsule(const YamlReader& r, const YAML::Node& o) {
  r.CheckKeys(o, "capsule obstacle", {"capsule", "pose", "velocity", "name"});
  const YAML::Node c = o["capsule"];
  r.CheckKeys(c, "capsule", {"a", "b", "radius"}, "{a: [x, y, z], b: [x, y, z], radius: r}");
  CapsuleShape capsule;
  capsule.a = ToVec3(r.Vec3(c, "a"));
  capsule.b = ToVec3(r.Vec3(c, "b"));
  capsule.radius = NonNegative(r, c, "radius", capsule.radius);
  WorldObstacle ob = WorldObstacle::Of(std::move(capsule));
  ParsePoseAndMotion(r, o, &ob);
  return ob;
}

std::vector<Vec3> InlinePoints(const YamlReader& r, const YAML::Node& list, int capacity) {
  std::vector<Vec3> pts;
  for (const auto& p : list) {
    if (static_cast<int>(pts.size()) >= capacity) {
      r.Fail(p, "more than the point capacity of " + std::to_string(capacity) + " points");
    }
    const std::vector<double> v = r.Numbers(p, "point", 3);
    pts.emplace_back(v[0], v[1], v[2]);
  }
  return pts;
}

WorldObstacle ParsePoints(const YamlReader& r, const YAML::Node& o) {
  r.CheckKeys(o, "points obstacle", {"points", "radius", "capacity", "pose", "velocity", "name"});
  PointSetShape set;
  set.radius = NonNegative(r, o, "radius", 0.0);
  const int capacity = r.Integer(o, "capacity", kDefaultPointCapacity);
  if (capacity < 1) r.Fail(o["capacity"], "'capacity' must be >= 1");
  WorldObstacle ob;
  ParsePoseAndMotion(r, o, &ob);
  const YAML::Node pts = o["points"];
  if (pts.IsSequence()) {
    set.points = std::make_shared<const std::vector<Vec3>>(InlinePoints(r, pts, capacity));
  } else {
    const std::string name = r.String(o, "points");
    set.file = ResolveFile(r.file(), name);
    try {
      set.points = std::make_shared<const std::vector<Vec3>>(LoadPointFile(set.file, capacity));
    } catch (const std::exception& e) {
      r.Fail(pts, "points '" + name + "': " + e.what());
    }
  }
  ob.shape = std::move(set);
  return ob;
}

// The forms an obstacle takes (docs/KEYS.md, Obstacles).
constexpr char kObstacleForms[] =
    "one of {center: [x, y, z], radius: r}, {box: {size: [x, y, z]}}, "
    "{capsule: {a: [x, y, z], b: [x, y, z], radius: r}}, {mesh: file}, {points: file}";

// An obstacle with none of the keys that name a kind: its unknown key is named with the
// nearest known one (`centre` -> 'center'), else the kinds are listed.
[[noreturn]] void FailWithoutKind(const YamlReader& r, const YAML::Node& o) {
  const std::vector<std::string> known = {"center", "box",      "capsule", "mesh",
                                          "points", "radius",   "pose",    "velocity",
                                          "scale",  "capacity", "name"};
  for (const auto& kv : o) {
    if (!kv.first.IsScalar()) continue;
    const std::string key = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string near = YamlReader::Nearest(key, known);
    r.Fail(kv.first, "unknown key '" + key + "' in obstacle" +
                         (near.empty() ? "" : ": did you mean '" + near + "'?") +
                         " (an obstacle is " + kObstacleForms + ")");
  }
  r.Fail(o, std::string(
                "an obstacle needs 'center' (a sphere), 'box', 'capsule', 'mesh' or 'points': ") +
                kObstacleForms);
}

// The optional `name` of the last obstacle of *out: valid and not an earlier one's.
void ParseName(const YamlReader& r, const YAML::Node& o, std::vector<WorldObstacle>* out) {
  const YAML::Node n = o["name"];
  if (!n) return;
  WorldObstacle& ob = out->back();
  ob.name = r.String(o, "name");
  std::string error;
  if (!ValidObstacleName(ob.name, &error)) r.Fail(n, error);
  for (size_t i = 0; i + 1 < out->size(); ++i) {
    if ((*out)[i].name == ob.name) r.Fail(n, "obstacle name '" + ob.name + "' is given twice");
  }
}

}  // namespace

std::vector<WorldObstacle> ParseObstacles(const YamlReader& r, const YAML::Node& root) {
  std::vector<WorldObstacle> out;
  const YAML::Node obs = root["obstacles"];
  if (!obs) return out;
  if (!obs.IsSequence()) r.Fail(obs, "'obstacles' must be a list");
  for (const auto& o : obs) {
    if (!o.IsMap()) r.Fail(o, std::string("an obstacle must be a mapping, ") + kObstacleForms);
    if (o["center"]) {
      // `center` makes a sphere; a box, capsule or point set given one too was meant to be
      // placed, which their `pose` does (a sphere's drawing `mesh` goes with `center`).
      const std::pair<const char*, const char*> placed[] = {
          {"box", "box"}, {"capsule", "capsule"}, {"points", "point set"}};
      for (const auto& [key, words] : placed) {
        if (o[key]) {
          r.Fail(o["center"], std::string("'center' places a sphere; a ") + words +
                                  " is placed with 'pose: [x, y, z, roll, pitch, yaw]'");
        }
      }
      out.push_back(ParseSphere(r, o));
    } else if (o["box"]) {
      out.push_back(ParseBox(r, o));
    } else if (o["capsule"]) {
      out.push_back(ParseCapsule(r, o));
    } else if (o["points"]) {
      out.push_back(ParsePoints(r, o));
    } else if (o["mesh"]) {
      out.push_back(ParseMesh(r, o));
    } else {
      FailWithoutKind(r, o);
    }
    ParseName(r, o, &out);
  }
  return out;
}

void WriteObstacle(std::ostream& os, const WorldObstacle& o) {
  auto vec = [&os](const Vec3& v) { os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]"; };
  auto pose = [&]() {
    os << ", pose: [" << o.center.x() << ", " << o.center.y() << ", " << o.center.z() << ", "
       << o.rpy.x() << ", " << o.rpy.y() << ", " << o.rpy.z() << "], velocity: ";
    vec(o.velocity);
  };
  os << "{";
  if (!o.name.empty()) os << "name: \"" << o.name << "\", ";  // quoted: "1.5" stays a name
  std::visit(
      Overloaded{[&](const SphereShape& sphere) {
                   os << "center: ";
                   vec(o.center);
                   os << ", radius: " << sphere.radius << ", velocity: ";
                   vec(o.velocity);
                   if (!sphere.draw_mesh.empty()) os << ", mesh: " << sphere.draw_mesh;
                 },
                 [&](const CapsuleShape& capsule) {
                   os << "capsule: {a: ";
                   vec(capsule.a);
                   os << ", b: ";
                   vec(capsule.b);
                   os << ", radius: " << capsule.radius << "}";
                   pose();
                 },
                 [&](const BoxShape& box) {
                   os << "box: {size: ";
                   vec(box.size);
                   os << "}";
                   pose();
                 },
                 [&](const MeshShape& mesh) {
                   os << "mesh: \"" << mesh.file << "\", scale: " << mesh.scale;
                   pose();
                 },
                 [&](const PointSetShape& set) {
                   os << "points: ";
                   if (!set.file.empty()) {
                     os << "\"" << set.file << "\"";
                   } else {
                     os << "[";
                     const std::vector<Vec3>& pts = *set.points;
                     for (size_t i = 0; i < pts.size(); ++i) {
                       if (i) os << ", ";
                       vec(pts[i]);
                     }
                     os << "]";
                   }
                   os << ", radius: " << set.radius;
                   if (set.points && static_cast<int>(set.points->size()) > kDefaultPointCapacity) {
                     os << ", capacity: " << set.points->size();
                   }
                   pose();
                 }},
      o.shape);
  os << "}";
}

}  // namespace tendril
