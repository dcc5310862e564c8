#include "core/geometry/point_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tendril {
namespace {

// Closest point q of a convex set at unsigned distance |p - q|: the gradient points away from q.
SurfacePoint Outside(const Vec3& p, const Vec3& q) {
  SurfacePoint s;
  s.point = q;
  const Vec3 d = p - q;
  s.distance = d.norm();
  if (s.distance > 0) s.gradient = d / s.distance;
  return s;
}

// Below this the offset from a core point is rounding noise, not a direction [m].
constexpr double kCoreEpsilon = 1e-13;

// Distance to the "core" point c of a solid, minus its radius r (sphere, capsule). `across`: a
// unit direction along which c + r across is on the surface, for p == c.
SurfacePoint RoundedCore(const Vec3& p, const Vec3& c, double r, const Vec3& across) {
  SurfacePoint s;
  const Vec3 d = p - c;
  const double n = d.norm();
  s.distance = n - r;
  if (n > kCoreEpsilon) {
    s.gradient = d / n;
    s.point = c + r * s.gradient;
  } else {
    // At the core (to rounding): every surface point around it is closest and the direction of
    // d is noise; the zero vector is a subgradient.
    s.point = c + r * across;
  }
  return s;
}

}  // namespace

double SegmentParameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  if (!(l2 > 0)) return 0;
  return std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
}

SurfacePoint PointSphereDistance(const Vec3& p, const Vec3& c, double r) {
  return RoundedCore(p, c, r, Vec3::UnitX());
}

SurfacePoint PointCapsuleDistance(const Vec3& p, const Vec3& a, const Vec3& b, double r) {
  const double t = SegmentParameter(p, a, b);
  const Vec3 ab = b - a;
  const double len = ab.norm();
  const Vec3 across = len > 0 ? Vec3((ab / len).unitOrthogonal()) : Vec3::UnitX();
  const Vec3 c = a + t * ab;
  if (t > 0 && t < 1) {
    // The offset is normal to the axis; drop the rounding noise along it (it would tilt the
    // surface point into the capsule for p near the axis).
    const Vec3 u = ab / len;
    const Vec3 d = p - c;
    return RoundedCore(c + (d - d.dot(u) * u), c, r, across);
  }
  return RoundedCore(p, c, r, across);
}

SurfacePoint PointBoxDistance(const Vec3& p, const Vec3& half, const Iso3& pose,
                              const Iso3& pose_inv) {
  const Vec3 x = pose_inv * p;
  const Vec3 excess = x.cwiseAbs() - half;
  SurfacePoint s;
  if (excess.maxCoeff() > 0) {
    // Outside: the clamped point; the distance is the norm of the positive excess.
    const Vec3 q = x.cwiseMax(-half).cwiseMin(half);
    const Vec3 d = x - q;
    s.distance = d.norm();
    s.point = pose * q;
    s.gradient = pose.linear() * (d / s.distance);
    return s;
  }
  // Inside or on the surface: the nearest face (the largest excess, <= 0); its outward normal is
  // the gradient (a subgradient where faces tie).
  int k = 0;
  excess.maxCoeff(&k);
  const double sign = x[k] < 0 ? -1.0 : 1.0;
  Vec3 q = x;
  q[k] = sign * half[k];
  s.distance = excess[k];
  s.point = pose * q;
  s.gradient = sign * pose.linear().col(k);
  return s;
}

SurfacePoint PointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  const double scale = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (!(ab.cross(ac).squaredNorm() > 1e-24 * scale * scale)) {
    // Degenerate (a segment or a point): the nearest of the three edges.
    const Vec3 e[3][2] = {{a, b}, {b, c}, {c, a}};
    SurfacePoint best;
    best.distance = std::numeric_limits<double>::infinity();
    for (const auto& edge : e) {
      const double t = SegmentParameter(p, edge[0], edge[1]);
      const SurfacePoint s = Outside(p, edge[0] + t * (edge[1] - edge[0]));
      if (s.distance < best.distance) best = s;
    }
    return best;
  }
  // Voronoi regions of the corners, the edges and the face (Ericson, Real-Time Collision
  // Detection, 5.1.5).
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return Outside(p, a);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return Outside(p, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return Outside(p, a + (d1 / (d1 - d3)) * ab);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return Outside(p, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return Outside(p, a + (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return Outside(p, b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  }
  const double denom = 1.0 / (va + vb + vc);
  return Outside(p, a + ab * (vb * denom) + ac * (vc * denom));
}

}  // namespace tendril
