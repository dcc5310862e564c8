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
#include <limits>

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
  bool sample_done[kMaxArcPieces + 1] = {};
  Interval intervals[kMaxIntervals];
};

// Lower bound of f on the arc piece between evaluations ea and eb.
inline double ArcPieceLowerBound(const Arc& arc, const ArcEval& ea, const ArcEval& eb) {
  const double fa = ea.s.distance, fb = eb.s.distance;
  // kappa h^2 / 8 >= the sagitta 2 sin^2(kappa h / 4) / kappa, without trigonometry.
  const double h = eb.sigma - ea.sigma;
  const double sag = 0.125 * arc.kappa * h * h;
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

// A lower bound of the distance from the backbone to anything in `box`, tight to second order in
// the piece length: the tangent bound on the distance to the box itself (convex), on the pieces
// whose balls come within `limit`. The value may be `limit` itself where a piece provably stays
// at or beyond it (still a lower bound); it returns as soon as some piece can be below.
inline double ArcBoxTightBound(const ArcSampling& sampling, const Aabb& box, double limit) {
  if (sampling.pieces == 0) return DistanceToAabb(box, sampling.x[0]);
  const double far = AabbDistance(sampling.box, box);
  if (far >= limit) return far;
  struct BoxDistance {
    double f;
    Vec3 g;  // gradient (0 inside)
  };
  auto eval = [&](int k) {
    const Vec3 d = sampling.x[k] - sampling.x[k].cwiseMax(box.lo).cwiseMin(box.hi);
    BoxDistance e{d.norm(), Vec3::Zero()};
    if (e.f > 0) e.g = d / e.f;
    return e;
  };
  auto ball_squared = [&](int k) {
    return (box.lo - sampling.centre[k])
        .cwiseMax(sampling.centre[k] - box.hi)
        .cwiseMax(Vec3::Zero())
        .squaredNorm();
  };
  double lb = std::numeric_limits<double>::infinity();
  int have = -1;
  BoxDistance a{0, Vec3::Zero()}, b{0, Vec3::Zero()};
  for (int k = 0; k < sampling.pieces; ++k) {
    const double reach = limit + sampling.ball_radius[k];
    const double d2 = ball_squared(k);
    if (reach > 0 && d2 >= reach * reach) {  // the ball stays beyond the limit
      lb = std::min(lb, limit);
      continue;
    }
    if (have != k) a = eval(k);
    b = eval(k + 1);
    const double L = sampling.chord_length[k];
    const Vec3& u = sampling.chord_unit[k];
    const double ga = a.g.dot(u), gb = b.g.dot(u);
    double m;
    if (ga >= 0) {
      m = a.f;
    } else if (gb <= 0) {
      m = b.f;
    } else {
      m = a.f + ga * std::clamp((b.f - a.f - gb * L) / (ga - gb), 0.0, L);
    }
    // Tangent and Lipschitz bounds on the chord less the sagitta, or the ball if tighter.
    const double chord = std::max(m, 0.5 * (a.f + b.f - L)) - sampling.sagitta_bound;
    lb = std::min(lb, std::max(chord, std::sqrt(d2) - sampling.ball_radius[k]));
    a = b;
    have = k + 1;
    if (lb < limit) {
      // Must be visited; the remaining pieces' balls keep the value a lower bound for later
      // comparisons against a smaller limit.
      for (int j = k + 1; j < sampling.pieces; ++j) {
        lb = std::min(lb, std::sqrt(ball_squared(j)) - sampling.ball_radius[j]);
      }
      return lb;
    }
  }
  return lb;
}

// Minimises dist(x(sigma)) over the arc, where dist(x) -> SurfacePoint is the primitive's exact
// signed distance. Returns false when the minimum is provably >= stop - tolerance; otherwise
// *best is within `tolerance` of the minimum. `sampling` is SampleArc(arc). Only
// the pieces whose balls come within stop of `box` (a box around the primitive) are searched,
// and only their end samples are evaluated.
template <class Dist>
bool MinimiseOnArc(const Arc& arc, const ArcSampling& sampling, const Aabb& box, const Dist& dist,
                   double stop, ArcSearchScratch* scratch, ArcEval* best,
                   double tolerance = kArcTolerance) {
  using Interval = ArcSearchScratch::Interval;
  ArcEval* ev = scratch->evals;
  Interval* stack = scratch->intervals;
  // Samples k = 0..pieces live in ev[k], evaluated on first use; halvings are appended.
  bool* done = scratch->sample_done;
  const int ns = sampling.pieces + 1;
  for (int k = 0; k < ns; ++k) done[k] = false;
  int ne = ns;
  double best_f = std::numeric_limits<double>::infinity();
  int best_i = -1;
  auto evaluate = [&](int i) {
    ev[i].s = dist(ev[i].x);
    if (ev[i].s.distance < best_f) {
      best_f = ev[i].s.distance;
      best_i = i;
    }
  };
  auto sample = [&](int k) {
    if (done[k]) return;
    done[k] = true;
    ev[k].sigma = sampling.sigma[k];
    ev[k].x = sampling.x[k];
    evaluate(k);
  };
  auto limit = [&] { return std::min(stop, best_f) - tolerance; };
  if (sampling.pieces == 0) sample(0);
  int top = 0;
  for (int k = 0; k < sampling.pieces; ++k) {
    // The box bounds the unsigned distance only: no cull where the ball reaches into it.
    const double ball = DistanceToAabb(box, sampling.centre[k]) - sampling.ball_radius[k];
    if (ball > 0 && ball >= limit()) continue;
    sample(k);
    sample(k + 1);
    const double lb = ArcPieceLowerBound(arc, ev[k], ev[k + 1]);
    if (lb < limit() && top < ArcSearchScratch::kMaxIntervals) stack[top++] = {k, k + 1, lb};
  }
  while (top > 0) {
    const Interval iv = stack[--top];
    if (iv.bound >= limit()) continue;
    const double sa = ev[iv.a].sigma, sb = ev[iv.b].sigma;
    if (ne == ArcSearchScratch::kMaxEvals || sb - sa < 1e-12) continue;  // resolution reached
    const int m = ne++;
    ev[m].sigma = 0.5 * (sa + sb);
    ev[m].x = arc.Point(ev[m].sigma);
    evaluate(m);
    const double lb_left = ArcPieceLowerBound(arc, ev[iv.a], ev[m]);
    const double lb_right = ArcPieceLowerBound(arc, ev[m], ev[iv.b]);
    // Depth first, the more promising half on top.
    const Interval left{iv.a, m, lb_left}, right{m, iv.b, lb_right};
    const Interval& first = lb_left <= lb_right ? right : left;
    const Interval& second = lb_left <= lb_right ? left : right;
    if (first.bound < limit() && top < ArcSearchScratch::kMaxIntervals) stack[top++] = first;
    if (second.bound < limit() && top < ArcSearchScratch::kMaxIntervals) stack[top++] = second;
  }
  if (best_i < 0 || !(best_f < stop)) return false;
  *best = ev[best_i];
  return true;
}

}  // namespace tendril
