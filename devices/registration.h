// Tracker-to-robot registration: the least-squares rigid transform between point pairs
// (Kabsch / Umeyama without scale), e.g. tip positions measured by the tracker against the same
// tip positions from the arm's kinematics.
#pragma once

#include <string>
#include <vector>

#include "core/base/types.h"

namespace tendril::devices {

struct RigidFit {
  Iso3 transform = Iso3::Identity();  // maps `from` points onto `to` points
  double rms = 0;                     // residual RMS [same unit as the points]
  double max_error = 0;
};

// Finds T minimizing sum |T * from[i] - to[i]|^2 over rotations and translations. Needs at
// least 3 non-collinear pairs; false with *error otherwise.
bool FitRigidTransform(const std::vector<Vec3>& from, const std::vector<Vec3>& to, RigidFit* fit,
                       std::string* error);

}  // namespace tendril::devices
