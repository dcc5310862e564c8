// The world of a recorded cycle, every kind, as the planner saw it (docs/CONVENTIONS.md,
// Recordings): what replay draws, `--verify` plans against and the figures measure. The
// recording keeps every obstacle's id, pose and shape numbers (record type 11); the triangles
// and points come from the part's scenario obstacle of the same id when it has that shape, else
// from the obstacle's file, loaded once.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/record/recording.h"
#include "core/world/scenario.h"

namespace tendril {

class RecordedWorld {
 public:
  // Every obstacle of `cycle` of `rec`, whose part's scenario is `part`, by id, with its
  // geometry. A recording without obstacle tables (its world was spheres numbered in order, or
  // it was written before tables were) gives the cycle's spheres, with the drawing mesh of the
  // part's sphere obstacle of their place, and the part's other kinds moving as it describes
  // them on the cycle's clock. An obstacle whose file cannot be loaded here is left without
  // geometry and named in warning().
  std::vector<WorldObstacle> At(const Recording& rec, size_t cycle, const Scenario& part);
  // Gives the meshes and point sets of `obstacles` (a table's) their geometry.
  void AttachGeometry(const Scenario& part, std::vector<WorldObstacle>* obstacles) {
    for (WorldObstacle& o : *obstacles) Attach(part, &o);
  }
  const std::string& warning() const { return warning_; }

 private:
  void Attach(const Scenario& part, WorldObstacle* o);

  std::map<std::pair<std::string, double>, std::shared_ptr<const TriangleMesh>> meshes_;
  std::map<std::string, std::shared_ptr<const std::vector<Vec3>>> points_;
  std::string warning_;
};

}  // namespace tendril
