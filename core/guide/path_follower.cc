#include "core/guide/path_follower.h"

#include <algorithm>
#include <cmath>

namespace tendril {
namespace {

double MetricNorm(const VecQ& metric, const VecQ& d) { return d.cwiseProduct(metric).norm(); }

}  // namespace

Carrot FollowPath(const std::vector<VecQ>& waypoints, const std::vector<Vec3>& tip_curve,
                  const VecQ& metric, const VecQ& q, int progress, const FollowerOptions& options) {
  Carrot c;
  const int pieces = static_cast<int>(waypoints.size()) - 1;
  if (pieces <= 0) {
    c.q = waypoints.front();
    c.tip = tip_curve.front();
    c.off_path = MetricNorm(metric, q - c.q);
    c.at_end = true;
    return c;
  }
  // 1. The closest point of the pieces in the window.
  const int first = std::clamp(progress, 0, pieces - 1);
  const int last = std::min(pieces - 1, first + std::max(options.window, 1) - 1);
  double best = 1e300;
  for (int k = first; k <= last; ++k) {
    const VecQ d = (waypoints[k + 1] - waypoints[k]).cwiseProduct(metric);
    const VecQ e = (q - waypoints[k]).cwiseProduct(metric);
    const double dd = d.squaredNorm();
    const double t = dd > 0 ? std::clamp(e.dot(d) / dd, 0.0, 1.0) : 0.0;
    const double dist = (e - t * d).norm();
    if (dist < best) {
      best = dist;
      c.piece = k;
      c.fraction = t;
    }
  }
  c.off_path = best;

  // 2. Walk `lookahead` along the path from there.
  int k = c.piece;
  double t = c.fraction;
  double left = options.lookahead;
  for (;;) {
    const double len = MetricNorm(metric, waypoints[k + 1] - waypoints[k]);
    const double rest = (1 - t) * len;
    if (rest >= left && len > 0) {
      t += left / len;
      break;
    }
    left -= rest;
    if (k + 1 == pieces) {
      t = 1;
      c.at_end = true;
      break;
    }
    ++k;
    t = 0;
  }
  c.at_end = c.at_end || (k == pieces - 1 && t >= 1.0);
  c.carrot_piece = k;
  c.carrot_fraction = t;
  c.q = waypoints[k] + t * (waypoints[k + 1] - waypoints[k]);
  c.tip = tip_curve[k] + t * (tip_curve[k + 1] - tip_curve[k]);
  return c;
}

VecQ CarrotAttraction(const Carrot& carrot, const VecQ& q, double gain) {
  return gain * (carrot.q - q);
}

}  // namespace tendril
