#include "core/world/obstacle.h"

#include <algorithm>
#include <cstdio>

#include "core/base/enum_table.h"
#include "core/base/overloaded.h"
#include "core/model/kinematics.h"

namespace tendril {

namespace {

// Every kind once, row i for the kind of value i.
struct ObstacleKindRow {
  ObstacleKind kind;
  const char* name;
  const char* label;
};
constexpr ObstacleKindRow kKindRows[] = {{ObstacleKind::kSphere, "sphere", "sphere"},
                                         {ObstacleKind::kCapsule, "capsule", "capsule"},
                                         {ObstacleKind::kBox, "box", "box"},
                                         {ObstacleKind::kMesh, "mesh", "mesh"},
                                         {ObstacleKind::kPointSet, "points", "point set"}};
constexpr int kKinds = static_cast<int>(sizeof kKindRows / sizeof kKindRows[0]);
static_assert(RowsInEnumOrder(kKindRows, &ObstacleKindRow::kind),
              "kKindRows: one row per ObstacleKind, in enum order");
static_assert(static_cast<int>(ObstacleKind::kPointSet) == kKinds - 1, "a kind without a row");

}  // namespace

const char* ObstacleKindName(ObstacleKind kind) {
  const int i = static_cast<int>(kind);
  return i >= 0 && i < kKinds ? kKindRows[i].name : "?";
}

const char* ObstacleKindLabel(ObstacleKind kind) {
  const int i = static_cast<int>(kind);
  return i >= 0 && i < kKinds ? kKindRows[i].label : "?";
}

bool ValidObstacleName(const std::string& name, std::string* error) {
  if (name.empty() || name.size() > kMaxObstacleNameLength) {
    *error = "an obstacle name has 1 to " + std::to_string(kMaxObstacleNameLength) +
             " characters, got " + std::to_string(name.size());
    return false;
  }
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) {
      *error = "obstacle name '" + name + "': only letters, digits, '_', '.' and '-' are allowed";
      return false;
    }
  }
  // `<kind>-<n>` and `<kind>-i<n>` name unnamed obstacles by id or index: never a given name.
  for (const ObstacleKindRow& row : kKindRows) {
    const std::string prefix = std::string(row.name) + "-";
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    size_t at = prefix.size();
    if (at < name.size() && name[at] == 'i') ++at;
    if (at < name.size() && name.find_first_not_of("0123456789", at) == std::string::npos) {
      *error = "obstacle name '" + name + "' is of the form <kind>-<n>, which names obstacles " +
               "without a name: choose another";
      return false;
    }
  }
  return true;
}

double* RadiusOf(ObstacleShape* shape) {
  return std::visit(Overloaded{[](SphereShape& sphere) { return &sphere.radius; },
                               [](CapsuleShape& capsule) { return &capsule.radius; },
                               [](BoxShape&) -> double* { return nullptr; },
                               [](MeshShape&) -> double* { return nullptr; },
                               [](PointSetShape& set) { return &set.radius; }},
                    *shape);
}

const double* RadiusOf(const ObstacleShape& shape) {
  return RadiusOf(const_cast<ObstacleShape*>(&shape));
}

double MeshScaleOf(const WorldObstacle& o) {
  const MeshShape* mesh = std::get_if<MeshShape>(&o.shape);
  return mesh ? mesh->scale : 1;
}

Iso3 WorldObstacle::PoseAt(double t) const {
  Iso3 pose = Iso3::Identity();
  pose.linear() = BaseRotation(rpy.x(), rpy.y(), rpy.z());
  pose.translation() = At(t);
  return pose;
}

Obstacle WorldObstacle::PlanningSphere(double t) const {
  if (const auto* sphere = std::get_if<SphereShape>(&shape)) return {At(t), sphere->radius, id};
  // A ball around the obstacle in its frame, moved with its pose.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  auto grow = [&lo, &hi](const Vec3& p, double r) {
    lo = lo.cwiseMin(p - Vec3::Constant(r));
    hi = hi.cwiseMax(p + Vec3::Constant(r));
  };
  std::visit(Overloaded{[](const SphereShape&) {},
                        [&grow](const CapsuleShape& capsule) {
                          grow(capsule.a, capsule.radius);
                          grow(capsule.b, capsule.radius);
                        },
                        [&grow](const BoxShape& box) {
                          grow(-0.5 * box.size, 0);
                          grow(0.5 * box.size, 0);
                        },
                        [&grow](const MeshShape& mesh) {
                          if (!mesh.triangles) return;
                          grow(mesh.triangles->box().lo, 0);
                          grow(mesh.triangles->box().hi, 0);
                        },
                        [&grow](const PointSetShape& set) {
                          if (!set.points) return;
                          for (const Vec3& p : *set.points) grow(p, set.radius);
                        }},
             shape);
  if (!(lo.array() <= hi.array()).all()) return {At(t), 0, id};
  const Vec3 mid = 0.5 * (lo + hi);
  return {PoseAt(t) * mid, 0.5 * (hi - lo).norm(), id};
}

std::string WorldObstacle::Describe() const {
  char text[160];
  std::visit(Overloaded{[&text](const SphereShape& sphere) {
                          std::snprintf(text, sizeof text, "sphere r %.4f", sphere.radius);
                        },
                        [&text](const CapsuleShape& capsule) {
                          std::snprintf(text, sizeof text, "capsule r %.4f length %.4f",
                                        capsule.radius, (capsule.b - capsule.a).norm());
                        },
                        [&text](const BoxShape& box) {
                          std::snprintf(text, sizeof text, "box %.4f x %.4f x %.4f", box.size.x(),
                                        box.size.y(), box.size.z());
                        },
                        [&text](const MeshShape& mesh) {
                          std::snprintf(text, sizeof text, "mesh '%s' x %g (%d triangles)",
                                        mesh.file.c_str(), mesh.scale,
                                        mesh.triangles ? mesh.triangles->num_triangles() : 0);
                        },
                        [&text](const PointSetShape& set) {
                          std::snprintf(text, sizeof text, "points %d r %.4f",
                                        set.points ? static_cast<int>(set.points->size()) : 0,
                                        set.radius);
                        }},
             shape);
  return name.empty() ? text : "'" + name + "' " + text;
}

}  // namespace tendril
