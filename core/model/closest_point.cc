#include "core/model/closest_point.h"

#include <algorithm>
#include <cmath>

namespace tendril {
namespace {

// Squared distance f(sigma) = |p(sigma) - c|^2 and half its derivative g = (p - c) . t, in
// the segment's base frame.
struct ArcSample {
  double sigma = 0;
  Vec3 p = Vec3::Zero();
  Vec3 t = Vec3::UnitZ();
  double f = 0;
  double g = 0;
};

ArcSample Sample(double ux, double uy, double sigma, const Vec3& c) {
  ArcSample a;
  a.sigma = sigma;
  ArcPointTangent(ux, uy, sigma, &a.p, &a.t);
  const Vec3 d = a.p - c;
  a.f = d.squaredNorm();
  a.g = d.dot(a.t);
  return a;
}

// The distance to a circle changes monotonically with the angle from the nearest point up to
// half a turn, so samples less than ~1 rad apart bracket every local minimum.
constexpr double kMaxSampleAngle = 1.0;  // [rad]
constexpr int kMaxSamples = 16;
constexpr int kMaxNewtonIterations = 40;

// Minimises f on [lo, hi] (lo.g < 0 < hi.g: a root of g inside) by Newton on g, safeguarded by
// bisection: dg/dsigma = 1 + (p - c) . (w x t), w = (-uy, ux, 0) the arc's rotation rate.
ArcSample RefineInBracket(double ux, double uy, const Vec3& c, ArcSample lo, ArcSample hi,
                          const ArcSample& start, double tol) {
  const Vec3 w(-uy, ux, 0);
  ArcSample x = start;
  for (int it = 0; it < kMaxNewtonIterations; ++it) {
    const double dg = 1 + (x.p - c).dot(w.cross(x.t));
    double next = dg > 0 ? x.sigma - x.g / dg : -1;
    if (!(next > lo.sigma && next < hi.sigma)) next = 0.5 * (lo.sigma + hi.sigma);
    const double step = std::abs(next - x.sigma);
    x = Sample(ux, uy, next, c);
    if (x.g < 0)
      lo = x;
    else
      hi = x;
    if (step < tol || x.g == 0 || hi.sigma - lo.sigma < tol) break;
  }
  return x;
}

}  // namespace

ArcClosestPoint ClosestPointOnSegment(const KinematicsWorkspace& ws, int segment,
                                      const Vec3& point) {
  const SegmentShape& sh = ws.shape[segment];
  const Mat3& R = ws.frame_R[segment];
  const Vec3 c = R.transpose() * (point - ws.frame_o[segment]);
  const double s = sh.s;
  const double angle = sh.kappa() * s;
  const int n = std::clamp(static_cast<int>(std::ceil(angle / kMaxSampleAngle)), 2, kMaxSamples);

  // 1. Samples at sigma = k s / n bracket the minima.
  ArcSample samples[kMaxSamples + 1];
  for (int k = 0; k <= n; ++k) samples[k] = Sample(sh.ux, sh.uy, s * k / n, c);

  // 2. Refine around every discrete local minimum; keep the best.
  const double tol = 1e-13 * std::max(s, 1e-3);
  ArcSample best = samples[0];
  for (int k = 0; k <= n; ++k) {
    const bool left_ok = k == 0 || samples[k].f <= samples[k - 1].f;
    const bool right_ok = k == n || samples[k].f <= samples[k + 1].f;
    if (!left_ok || !right_ok) continue;
    ArcSample cand = samples[k];
    // f decreases into the bracket [k-1, k] if g > 0, into [k, k+1] if g < 0.
    if (cand.g > 0 && k > 0) {
      if (samples[k - 1].g < 0) {
        cand = RefineInBracket(sh.ux, sh.uy, c, samples[k - 1], samples[k], samples[k], tol);
      }
    } else if (cand.g < 0 && k < n) {
      if (samples[k + 1].g > 0) {
        cand = RefineInBracket(sh.ux, sh.uy, c, samples[k], samples[k + 1], samples[k], tol);
      }
    }
    if (cand.f < best.f) best = cand;
  }

  ArcClosestPoint r;
  r.xi = s > 0 ? std::clamp(best.sigma / s, 0.0, 1.0) : 0.0;
  r.distance = std::sqrt(best.f);
  r.position = ws.frame_o[segment] + R * best.p;
  return r;
}

}  // namespace tendril
