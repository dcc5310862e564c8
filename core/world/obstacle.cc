#include "core/world/obstacle.h"

#include <algorithm>
#include <cstdio>

#include "core/base/enum_table.h"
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

Iso3 WorldObstacle::PoseAt(double t) const {
  Iso3 pose = Iso3::Identity();
  pose.linear() = BaseRotation(rpy.x(), rpy.y(), rpy.z());
  pose.translation() = At(t);
  return pose;
}

Obstacle WorldObstacle::PlanningSphere(double t) const {
  if (kind == ObstacleKind::kSphere) return {At(t), radius, id};
  // A ball around the obstacle in its frame, moved with its pose.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  auto grow = [&lo, &hi](const Vec3& p, double r) {
    lo = lo.cwiseMin(p - Vec3::Constant(r));
    hi = hi.cwiseMax(p + Vec3::Constant(r));
  };
  switch (kind) {
    case ObstacleKind::kSphere:
      break;
    case ObstacleKind::kCapsule:
      grow(a, radius);
      grow(b, radius);
      break;
    case ObstacleKind::kBox:
      grow(-0.5 * size, 0);
      grow(0.5 * size, 0);
      break;
    case ObstacleKind::kMesh:
      if (shape) {
        grow(shape->box().lo, 0);
        grow(shape->box().hi, 0);
      }
      break;
    case ObstacleKind::kPointSet:
      if (points) {
        for (const Vec3& p : *points) grow(p, radius);
      }
      break;
  }
  if (!(lo.array() <= hi.array()).all()) return {At(t), 0, id};
  const Vec3 mid = 0.5 * (lo + hi);
  return {PoseAt(t) * mid, 0.5 * (hi - lo).norm(), id};
}

std::string WorldObstacle::Describe() const {
  char text[160];
  switch (kind) {
    case ObstacleKind::kSphere:
      std::snprintf(text, sizeof text, "sphere r %.4f", radius);
      break;
    case ObstacleKind::kCapsule:
      std::snprintf(text, sizeof text, "capsule r %.4f length %.4f", radius, (b - a).norm());
      break;
    case ObstacleKind::kBox:
      std::snprintf(text, sizeof text, "box %.4f x %.4f x %.4f", size.x(), size.y(), size.z());
      break;
    case ObstacleKind::kMesh:
      std::snprintf(text, sizeof text, "mesh '%s' x %g (%d triangles)", mesh.c_str(), scale,
                    shape ? shape->num_triangles() : 0);
      break;
    case ObstacleKind::kPointSet:
      std::snprintf(text, sizeof text, "points %d r %.4f",
                    points ? static_cast<int>(points->size()) : 0, radius);
      break;
  }
  return name.empty() ? text : "'" + name + "' " + text;
}

}  // namespace tendril
