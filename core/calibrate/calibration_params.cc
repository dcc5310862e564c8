#include "core/calibrate/calibration_params.h"

#include <cmath>

#include "core/model/tendon_routing.h"

namespace tendril {

void CalibrationParams::Add(const std::string& name, ParamKind kind, int tendon, int segment,
                            double value, double lower, double upper, double sigma) {
  ParamInfo p;
  p.name = name;
  p.kind = kind;
  p.tendon = tendon;
  p.segment = segment;
  p.lower = lower;
  p.upper = upper;
  p.prior_sigma = sigma;
  info_.push_back(p);
  values_.push_back(value);
}

// Bounds and priors around the start (docs/CALIBRATION.md, Parameters): angles +-20 degrees
// (prior 5), distances 50..150 % (prior 3 mm), zero offsets +-10 mm, slack 0..5 mm, segment
// lengths +-20 %, registration +-0.5 rad and +-0.2 m, marker +-50 mm.
CalibrationParams::CalibrationParams(const RobotModel& model)
    : num_segments_(model.num_segments()) {
  const std::vector<TendonRoute> routes = RoutingOrDefault(model);
  const double deg = M_PI / 180;
  for (int t = 0; t < 3 * num_segments_; ++t) {
    route_base_.push_back(size());
    const TendonRoute& r = routes[t];
    const std::string tn = "t" + std::to_string(t + 1);
    const int passes = t / 3 + 1;
    for (int k = 0; k < passes; ++k) {
      Add(tn + ".angle.s" + std::to_string(k + 1), ParamKind::kAngle, t, k, r.angle[k],
          r.angle[k] - 20 * deg, r.angle[k] + 20 * deg, 5 * deg);
    }
    for (int k = 0; k < passes; ++k) {
      Add(tn + ".distance.s" + std::to_string(k + 1), ParamKind::kDistance, t, k, r.distance[k],
          0.5 * r.distance[k], 1.5 * r.distance[k], 0.003);
    }
    Add(tn + ".zero_offset", ParamKind::kOffset, t, -1, r.zero_offset, r.zero_offset - 0.01,
        r.zero_offset + 0.01, 0.01);
    Add(tn + ".slack", ParamKind::kSlack, t, -1, r.slack, 0, 0.005, 0.002);
  }
  length_base_ = size();
  for (int k = 0; k < num_segments_; ++k) {
    const double L = model.segments[k].normal_length;
    Add("s" + std::to_string(k + 1) + ".length", ParamKind::kLength, -1, k, L, 0.8 * L, 1.2 * L,
        0.005);
  }
  reg_base_ = size();
  const Eigen::AngleAxisd aa(model.tracker.tracker_to_base.linear());
  const Vec3 rv = aa.angle() * aa.axis();
  const Vec3 tr = model.tracker.tracker_to_base.translation();
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Add(std::string("registration.r") + axes[a], ParamKind::kRotation, -1, -1, rv[a], rv[a] - 0.5,
        rv[a] + 0.5, 0.2);
  }
  for (int a = 0; a < 3; ++a) {
    Add(std::string("registration.") + axes[a], ParamKind::kTranslation, -1, -1, tr[a], tr[a] - 0.2,
        tr[a] + 0.2, 0.05);
  }
  const double m = model.tracker.tip_marker_offset;
  Add("tip_marker_offset", ParamKind::kMarker, -1, -1, m, m - 0.05, m + 0.05, 0.02);
}

RobotModel CalibrationParams::ToModel(const RobotModel& start) const {
  RobotModel m = start;
  m.routing.assign(3 * num_segments_, TendonRoute());
  for (int t = 0; t < 3 * num_segments_; ++t) {
    TendonRoute& r = m.routing[t];
    for (int k = 0; k <= t / 3; ++k) {
      r.angle[k] = values_[angle(t, k)];
      r.distance[k] = values_[distance(t, k)];
    }
    r.zero_offset = values_[offset(t)];
    r.slack = values_[slack(t)];
  }
  for (int k = 0; k < num_segments_; ++k) m.segments[k].normal_length = values_[length(k)];
  const Vec3 rv(values_[rotation(0)], values_[rotation(1)], values_[rotation(2)]);
  Iso3 reg = Iso3::Identity();
  if (rv.norm() > 0)
    reg.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  reg.translation() =
      Vec3(values_[translation(0)], values_[translation(1)], values_[translation(2)]);
  m.tracker.tracker_to_base = reg;
  m.tracker.tip_marker_offset = values_[marker()];
  return m;
}

}  // namespace tendril
