#include "core/geometry/arc.h"

#include <algorithm>
#include <cmath>

namespace tendril {
namespace {

constexpr double kMaxPieceAngle = 0.25;   // [rad]
constexpr double kMaxPieceLength = 0.01;  // [m]

}  // namespace

Vec3 Arc::Point(double sigma) const {
  if (kappa == 0) return origin + sigma * axis;
  // sin and cos of half the angle (one sincos): 1 - cos = 2 h^2, sin = 2 h c.
  const double half = 0.5 * kappa * sigma;
  const double h = std::sin(half), c = std::cos(half);
  return origin + (2 * h / kappa) * (h * bend + c * axis);
}

Arc SegmentArc(const KinematicsWorkspace& ws, int segment, double radius) {
  const SegmentShape& sh = ws.shape[segment];
  const Mat3& R = ws.frame_R[segment];
  Arc a;
  a.origin = ws.frame_o[segment];
  a.axis = R.col(2);
  a.kappa = sh.kappa();
  const double phi = sh.phi();
  a.bend = R * Vec3(std::cos(phi), std::sin(phi), 0);
  a.length = sh.s;
  a.radius = radius;
  return a;
}

Arc PointArc(const Vec3& p, double radius) {
  Arc a;
  a.origin = p;
  a.radius = radius;
  return a;
}

Arc TransformArc(const Iso3& T, const Arc& arc) {
  Arc a = arc;
  a.origin = T * arc.origin;
  a.axis = T.linear() * arc.axis;
  a.bend = T.linear() * arc.bend;
  return a;
}

double ArcSagitta(double kappa, double h) {
  if (kappa == 0) return 0;
  const double s = std::sin(0.25 * kappa * h);
  return 2 * s * s / kappa;
}

void SampleArc(const Arc& arc, ArcSampling* out) {
  ArcSampling& o = *out;
  if (!(arc.length > 0)) {
    o.pieces = 0;
    o.piece_length = 0;
    o.sagitta_bound = 0;
    o.sigma[0] = 0;
    o.x[0] = arc.origin;
    o.box = PointBox(arc.origin, 0);
    return;
  }
  const double by_angle = std::ceil(arc.kappa * arc.length / kMaxPieceAngle);
  const double by_length = std::ceil(arc.length / kMaxPieceLength);
  o.pieces = static_cast<int>(std::clamp(std::max(by_angle, by_length), 1.0, 1.0 * kMaxArcPieces));
  o.piece_length = arc.length / o.pieces;
  o.sagitta_bound = 0.125 * arc.kappa * o.piece_length * o.piece_length;
  o.box = Aabb();
  for (int k = 0; k <= o.pieces; ++k) {
    o.sigma[k] = k == o.pieces ? arc.length : k * o.piece_length;
    o.x[k] = arc.Point(o.sigma[k]);
  }
  for (int k = 0; k < o.pieces; ++k) {
    o.centre[k] = 0.5 * (o.x[k] + o.x[k + 1]);
    // Half the chord, plus a rounding margin; at most half the piece length.
    const Vec3 chord = o.x[k + 1] - o.x[k];
    o.chord_length[k] = chord.norm();
    o.chord_unit[k] = o.chord_length[k] > 0 ? Vec3(chord / o.chord_length[k]) : Vec3::Zero();
    o.ball_radius[k] = 0.5 * o.chord_length[k] * (1 + 1e-12) + 1e-15;
    o.box.Extend(PointBox(o.centre[k], o.ball_radius[k]));
  }
}

double ArcBoxLowerBound(const ArcSampling& s, const Aabb& box) {
  if (s.pieces == 0) return DistanceToAabb(box, s.x[0]);
  const double far = AabbDistance(s.box, box);
  if (far > 0) return far;
  double lb = std::numeric_limits<double>::infinity();
  for (int k = 0; k < s.pieces; ++k) {
    lb = std::min(lb, DistanceToAabb(box, s.centre[k]) - s.ball_radius[k]);
  }
  return lb;
}

ArcPointResult ClosestArcPoint(const Arc& arc, const Vec3& q) {
  ArcPointResult r;
  const double theta_max = arc.kappa * arc.length;
  if (arc.kappa == 0 || theta_max < 1e-9) {
    // Straight within 1e-9 rad: the segment (its points are the arc's to ~1e-10 of the length).
    const double t =
        arc.length > 0 ? std::clamp((q - arc.origin).dot(arc.axis) / arc.length, 0.0, 1.0) : 0.0;
    r.sigma = t * arc.length;
  } else {
    // Circle centre C, position C + rho (cos theta (-bend) + sin theta axis).
    const double rho = 1 / arc.kappa;
    const Vec3 v = q - (arc.origin + rho * arc.bend);
    const double a = -v.dot(arc.bend), b = v.dot(arc.axis);
    double theta = 0;
    if (a * a + b * b > 0) {
      theta = std::atan2(b, a);
      if (theta < 0) theta += 2 * M_PI;
      if (theta > theta_max) theta = (theta - theta_max < 2 * M_PI - theta) ? theta_max : 0.0;
    }
    r.sigma = std::min(theta * rho, arc.length);
  }
  r.x = arc.Point(r.sigma);
  r.distance = (q - r.x).norm();
  return r;
}

}  // namespace tendril
