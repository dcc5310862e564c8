// The distance from an arc to a convex primitive, certified to kArcTolerance: branch and bound on
// the arc length (docs/ARCHITECTURE.md, Distances).
//
// f(sigma) = d(x(sigma)), with d the primitive's signed distance, convex in space. On a piece
// [a, b] the arc stays within its sagitta of the chord, and on the chord d is convex, so it lies
// above both tangent lines through the end samples (the gradients give their slopes) and moves at
// most 1 m per metre: min f >= max(tangent bound, Lipschitz bound) - sagitta. Pieces whose bound
// cannot beat the best sample by more than the tolerance are dropped; the others are halved.
// The bound's gap shrinks with the square of the piece length, so a few halvings suffice.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/geometry/arc.h"
#include "core/geometry/point_distance.h"

namespace tendril {

inline constexpr double kArcTolerance = 1e-7;  // the result is within this of the minimum [m]

struct ArcEval {
  double sigma = 0;
  Vec3 x = Vec3::Zero();  // backbone point
  SurfacePoint s;         // distance from x to the primitive, its closest point and gradient
};

// Preallocated pools of one search (no heap; one per caller).
struct ArcSearchScratch {
  static constexpr int kMaxEvals = 512;
  static constexpr int kMaxIntervals = 192;
  struct Interval {
    int a = 0, b = 0;  // indices into evals
    double bound = 0;
  };
  ArcEval evals[kMaxEvals];
  Interval intervals[kMaxIntervals];
};

// Lower bound of f on the arc piece between evaluations ea and eb.
inline double ArcPieceLowerBound(const Arc& arc, const ArcEval& ea, const ArcEval& eb) {
  const double fa = ea.s.distance, fb = eb.s.distance;
  const double sag = ArcSagitta(arc.kappa, eb.sigma - ea.sigma);
  const Vec3 chord = eb.x - ea.x;
  const double L = chord.norm();
  if (!(L > 0)) return std::min(fa, fb) - sag;
  const Vec3 u = chord / L;
  const double ga = ea.s.gradient.dot(u), gb = eb.s.gradient.dot(u);
  double m;
  if (ga >= 0) {
    m = fa;
  } else if (gb <= 0) {
    m = fb;
  } else {
    const double t = std::clamp((fb - fa - gb * L) / (ga - gb), 0.0, L);
    m = fa + ga * t;
  }
  const double lipschitz = 0.5 * (fa + fb - L);
  return std::max(m, lipschitz) - sag;
}

// Minimises dist(x(sigma)) over the arc, where dist(x) -> SurfacePoint is the primitive's exact
// signed distance. Returns false when the minimum is provably >= stop - kArcTolerance;
// otherwise *best is within kArcTolerance of the minimum. `sampling` is SampleArc(arc).
template <class Dist>
bool MinimiseOnArc(const Arc& arc, const ArcSampling& sampling, const Dist& dist, double stop,
                   ArcSearchScratch* scratch, ArcEval* best) {
  using Interval = ArcSearchScratch::Interval;
  ArcEval* ev = scratch->evals;
  Interval* stack = scratch->intervals;
  int ne = 0;
  int best_i = 0;
  for (int k = 0; k <= sampling.pieces; ++k) {
    ev[ne].sigma = sampling.sigma[k];
    ev[ne].x = sampling.x[k];
    ev[ne].s = dist(ev[ne].x);
    if (ev[ne].s.distance < ev[best_i].s.distance) best_i = ne;
    ++ne;
  }
  auto limit = [&] { return std::min(stop, ev[best_i].s.distance) - kArcTolerance; };
  int top = 0;
  for (int k = 0; k < sampling.pieces; ++k) {
    const double lb = ArcPieceLowerBound(arc, ev[k], ev[k + 1]);
    if (lb < limit()) stack[top++] = {k, k + 1, lb};
  }
  while (top > 0) {
    const Interval iv = stack[--top];
    if (iv.bound >= limit()) continue;
    const double sa = ev[iv.a].sigma, sb = ev[iv.b].sigma;
    if (ne == ArcSearchScratch::kMaxEvals || sb - sa < 1e-12) continue;  // resolution reached
    const int m = ne++;
    ev[m].sigma = 0.5 * (sa + sb);
    ev[m].x = arc.Point(ev[m].sigma);
    ev[m].s = dist(ev[m].x);
    if (ev[m].s.distance < ev[best_i].s.distance) best_i = m;
    const double lb_left = ArcPieceLowerBound(arc, ev[iv.a], ev[m]);
    const double lb_right = ArcPieceLowerBound(arc, ev[m], ev[iv.b]);
    // Depth first, the more promising half on top.
    const Interval left{iv.a, m, lb_left}, right{m, iv.b, lb_right};
    const Interval& first = lb_left <= lb_right ? right : left;
    const Interval& second = lb_left <= lb_right ? left : right;
    if (first.bound < limit() && top < ArcSearchScratch::kMaxIntervals) stack[top++] = first;
    if (second.bound < limit() && top < ArcSearchScratch::kMaxIntervals) stack[top++] = second;
  }
  if (!(ev[best_i].s.distance < stop)) return false;
  *best = ev[best_i];
  return true;
}

}  // namespace tendril
