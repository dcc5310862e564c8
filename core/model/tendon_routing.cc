#include "core/model/tendon_routing.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/model/kinematics.h"

namespace tendril {

TendonRoute DefaultRoute(const RobotModel& model, int tendon) {
  TendonRoute r;
  const int i = tendon / 3;
  for (int k = 0; k <= i; ++k) {
    r.angle[k] = 2 * M_PI * (tendon % 3) / 3 + model.segments[i].tendon_offset;
    r.distance[k] = model.segments[k].tendon_radius;
  }
  return r;
}

std::vector<TendonRoute> DefaultRouting(const RobotModel& model) {
  std::vector<TendonRoute> routes;
  for (int t = 0; t < 3 * model.num_segments(); ++t) routes.push_back(DefaultRoute(model, t));
  return routes;
}

std::vector<TendonRoute> RoutingOrDefault(const RobotModel& model) {
  return model.routing.empty() ? DefaultRouting(model) : model.routing;
}

double DeadBand(double e, double half_width) {
  const double m = std::max(0.0, std::abs(e) - half_width);
  return e < 0 ? -m : m;
}

namespace {

// Length change of a tendon at (angle, distance) in a segment of arc-length change ds and bend
// vector w = s u: ds - d (wx cos b + wy sin b) (docs/CONVENTIONS.md, Kinematics).
double PassChange(const TendonRoute& r, int k, double ds, double wx, double wy) {
  return ds - r.distance[k] * (wx * std::cos(r.angle[k]) + wy * std::sin(r.angle[k]));
}

}  // namespace

void PullsFromLengths(const RobotModel& model, const std::vector<TendonRoute>& routes,
                      const VecQ& q, VecQ* pulls) {
  const int n = model.num_segments();
  std::array<Vec3, kMaxSegments> shape;  // (ds, wx, wy) per segment
  for (int k = 0; k < n; ++k) {
    const SegmentShape sh = ShapeFromTendons(model.segments[k], q.segment<3>(TendonIndex(k, 0)));
    shape[k] = Vec3(sh.s - model.segments[k].normal_length, sh.s * sh.ux, sh.s * sh.uy);
  }
  pulls->resize(3 * n);
  for (int t = 0; t < 3 * n; ++t) {
    const TendonRoute r = routes.empty() ? DefaultRoute(model, t) : routes[t];
    double change = 0;
    for (int k = 0; k <= t / 3; ++k)
      change += PassChange(r, k, shape[k][0], shape[k][1], shape[k][2]);
    (*pulls)[t] = r.zero_offset - change;
  }
}

bool LengthsFromPulls(const RobotModel& model, const std::vector<TendonRoute>& routes,
                      const VecQ& pulls, bool with_slack, const VecQ& base_q, VecQ* q) {
  const int n = model.num_segments();
  std::array<Vec3, kMaxSegments> shape;
  for (int i = 0; i < n; ++i) {
    Mat3 M;
    Vec3 rhs;
    for (int j = 0; j < 3; ++j) {
      const TendonRoute r = routes.empty() ? DefaultRoute(model, 3 * i + j) : routes[3 * i + j];
      const double e = pulls[3 * i + j] - r.zero_offset;
      rhs[j] = -(with_slack ? DeadBand(e, r.slack) : e);
      for (int k = 0; k < i; ++k) rhs[j] -= PassChange(r, k, shape[k][0], shape[k][1], shape[k][2]);
      M.row(j) << 1, -r.distance[i] * std::cos(r.angle[i]), -r.distance[i] * std::sin(r.angle[i]);
    }
    const Eigen::FullPivLU<Mat3> lu(M);
    if (!lu.isInvertible()) return false;
    shape[i] = lu.solve(rhs);
  }
  VecQ out(model.dof());
  out.head<kBaseDof>() = base_q.head<kBaseDof>();
  for (int i = 0; i < n; ++i) {
    const double s = model.segments[i].normal_length + shape[i][0];
    const SegmentShape sh{s, shape[i][1] / s, shape[i][2] / s};
    out.segment<3>(TendonIndex(i, 0)) = TendonsFromShape(model.segments[i], sh);
  }
  *q = out;
  return true;
}

}  // namespace tendril
