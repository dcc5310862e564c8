// The calibration's parameters (docs/CALIBRATION.md, Parameters): per tendon its angle and
// distance in every segment it passes, its zero offset and slack; per segment its length; the
// tracker-to-base registration (rotation vector and translation) and the tip marker's offset along
// the last segment's tangent. All scalars, SI units, in one flat vector.
#pragma once

#include <string>
#include <vector>

#include "core/model/robot_model.h"

namespace tendril {

enum class ParamKind {
  kAngle,
  kDistance,
  kOffset,
  kSlack,
  kLength,
  kRotation,
  kTranslation,
  kMarker
};

struct ParamInfo {
  std::string name;  // "t4.angle.s1", "registration.x", ...
  ParamKind kind = ParamKind::kAngle;
  int tendon = -1;              // 0-based, or -1
  int segment = -1;             // 0-based segment the entry applies to, or -1
  double lower = 0, upper = 0;  // bounds [SI]
  double prior_sigma = 0;       // 1 sigma of the prior around the start [SI]
  // Shown in mm or degrees.
  bool angular() const { return kind == ParamKind::kAngle || kind == ParamKind::kRotation; }
};

class CalibrationParams {
 public:
  // The layout for `model`, with values taken from it (its routing or the default, its segment
  // lengths, its tracker registration and marker offset) and bounds around those.
  explicit CalibrationParams(const RobotModel& model);

  int size() const { return static_cast<int>(values_.size()); }
  const std::vector<ParamInfo>& info() const { return info_; }
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }
  int num_segments() const { return num_segments_; }

  // Index of each parameter in values().
  int angle(int tendon, int segment) const { return route_base_[tendon] + segment; }
  int distance(int tendon, int segment) const {
    return route_base_[tendon] + tendon / 3 + 1 + segment;
  }
  int offset(int tendon) const { return route_base_[tendon] + 2 * (tendon / 3 + 1); }
  int slack(int tendon) const { return offset(tendon) + 1; }
  int length(int segment) const { return length_base_ + segment; }
  int rotation(int axis) const { return reg_base_ + axis; }
  int translation(int axis) const { return reg_base_ + 3 + axis; }
  int marker() const { return reg_base_ + 6; }

  // `start` with these values written in: routing, segment lengths, registration, marker offset.
  RobotModel ToModel(const RobotModel& start) const;

 private:
  void Add(const std::string& name, ParamKind kind, int tendon, int segment, double value,
           double lower, double upper, double sigma);

  int num_segments_ = 0;
  std::vector<int> route_base_;
  int length_base_ = 0;
  int reg_base_ = 0;
  std::vector<double> values_;
  std::vector<ParamInfo> info_;
};

}  // namespace tendril
