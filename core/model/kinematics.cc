#include "core/model/kinematics.h"

#include <cmath>

namespace tendril {
namespace {

// Smooth functions of theta, evaluated through t = theta^2 so that they are exact and finite at
// theta = 0: series below the threshold, closed forms above it.
constexpr double kSeriesBelow = 0.04;  // theta < 0.2

struct ArcCoefficients {
  double f1;  // sin(t)/t
  double f2;  // (1 - cos t)/t^2
  double f3;  // (t - sin t)/t^3
  double g1;  // f1'(t)/t
  double g2;  // f2'(t)/t
};

ArcCoefficients Coefficients(double theta_sq) {
  ArcCoefficients c;
  const double t = theta_sq;
  if (t < kSeriesBelow) {
    c.f1 = 1 - t / 6 * (1 - t / 20 * (1 - t / 42 * (1 - t / 72)));
    c.f2 = 0.5 - t / 24 * (1 - t / 30 * (1 - t / 56 * (1 - t / 90)));
    c.f3 = 1.0 / 6 - t / 120 * (1 - t / 42 * (1 - t / 72 * (1 - t / 110)));
    c.g1 = -1.0 / 3 + t / 30 - t * t / 840 + t * t * t / 45360;
    c.g2 = -1.0 / 12 + t / 180 - t * t / 6720 + t * t * t / 453600;
  } else {
    const double th = std::sqrt(t);
    const double s = std::sin(th), co = std::cos(th);
    c.f1 = s / th;
    c.f2 = (1 - co) / t;
    c.f3 = (th - s) / (t * th);
    c.g1 = (th * co - s) / (t * th);
    c.g2 = (th * s - 2 * (1 - co)) / (t * t);
  }
  return c;
}

Mat3 Skew(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

// Rotation exp([w]) with w = sigma*(-uy, ux, 0), given the coefficients of theta = |w|.
Mat3 ArcRotation(const Vec3& w, const ArcCoefficients& c) {
  const Mat3 W = Skew(w);
  return Mat3::Identity() + c.f1 * W + c.f2 * W * W;
}

// Position of the arc end, p = [ux s^2 f2, uy s^2 f2, s f1].
Vec3 ArcPosition(double ux, double uy, double sigma, const ArcCoefficients& c) {
  const double s2 = sigma * sigma;
  return Vec3(ux * s2 * c.f2, uy * s2 * c.f2, sigma * c.f1);
}

// d p / d(ux, uy, sigma) as the columns of a 3x3 matrix.
Mat3 ArcPositionDerivative(double ux, double uy, double sigma, const ArcCoefficients& c) {
  const double s2 = sigma * sigma;
  const double k2 = ux * ux + uy * uy;
  Mat3 d;
  // theta = sigma*kappa; d f(theta)/d ux = g * sigma^2 * ux; d f/d sigma = g * sigma * kappa^2.
  d(0, 0) = s2 * c.f2 + ux * s2 * c.g2 * s2 * ux;
  d(1, 0) = uy * s2 * c.g2 * s2 * ux;
  d(2, 0) = sigma * c.g1 * s2 * ux;
  d(0, 1) = ux * s2 * c.g2 * s2 * uy;
  d(1, 1) = s2 * c.f2 + uy * s2 * c.g2 * s2 * uy;
  d(2, 1) = sigma * c.g1 * s2 * uy;
  d(0, 2) = ux * (2 * sigma * c.f2 + s2 * c.g2 * sigma * k2);
  d(1, 2) = uy * (2 * sigma * c.f2 + s2 * c.g2 * sigma * k2);
  d(2, 2) = c.f1 + sigma * c.g1 * sigma * k2;
  return d;
}

// Left Jacobian of SO(3) at w: d exp([w]) = [J_l dw] exp([w]).
Mat3 LeftJacobian(const Vec3& w, const ArcCoefficients& c) {
  const Mat3 W = Skew(w);
  return Mat3::Identity() + c.f2 * W + c.f3 * W * W;
}

}  // namespace

double SegmentShape::kappa() const { return std::hypot(ux, uy); }
double SegmentShape::phi() const { return (ux == 0 && uy == 0) ? 0.0 : std::atan2(uy, ux); }

SegmentShape ShapeFromTendons(const SegmentSpec& spec, const Vec3& l, Mat3* d_shape) {
  // l_j = s (1 - d (ux cos b_j + uy sin b_j)) with sum cos b_j = sum sin b_j = 0 and
  // orthogonality of the three directions give s and u in closed form, linear in l over s.
  const double d = spec.tendon_radius;
  // Deviations from the mean make equal tendons give exactly u = 0 (cos(2 pi/3) is inexact).
  SegmentShape shape;
  shape.s = (l[0] + l[1] + l[2]) / 3;
  double cx = 0, cy = 0;
  std::array<double, 3> cb, sb;
  for (int j = 0; j < 3; ++j) {
    const double b = 2 * M_PI * j / 3 + spec.tendon_offset;
    cb[j] = std::cos(b);
    sb[j] = std::sin(b);
    cx += (l[j] - shape.s) * cb[j];
    cy += (l[j] - shape.s) * sb[j];
  }
  const double scale = -2.0 / (3.0 * shape.s * d);
  shape.ux = scale * cx;
  shape.uy = scale * cy;
  if (d_shape) {
    for (int j = 0; j < 3; ++j) {
      (*d_shape)(0, j) = scale * cb[j] - shape.ux / (3 * shape.s);
      (*d_shape)(1, j) = scale * sb[j] - shape.uy / (3 * shape.s);
      (*d_shape)(2, j) = 1.0 / 3.0;
    }
  }
  return shape;
}

Vec3 TendonsFromShape(const SegmentSpec& spec, const SegmentShape& shape) {
  Vec3 l;
  for (int j = 0; j < 3; ++j) {
    const double b = 2 * M_PI * j / 3 + spec.tendon_offset;
    l[j] = shape.s * (1 - spec.tendon_radius * (shape.ux * std::cos(b) + shape.uy * std::sin(b)));
  }
  return l;
}

Vec3 TendonsFromArc(const SegmentSpec& spec, double kappa, double phi, double s) {
  return TendonsFromShape(spec, SegmentShape{s, kappa * std::cos(phi), kappa * std::sin(phi)});
}

void ArcTransform(double ux, double uy, double sigma, Vec3* p, Mat3* R) {
  const ArcCoefficients c = Coefficients(sigma * sigma * (ux * ux + uy * uy));
  if (p) *p = ArcPosition(ux, uy, sigma, c);
  if (R) *R = ArcRotation(Vec3(-sigma * uy, sigma * ux, 0), c);
}

void ArcPointTangent(double ux, double uy, double sigma, Vec3* p, Vec3* t) {
  // t = R e_z = (ux sigma f1, uy sigma f1, 1 - theta^2 f2), theta = kappa sigma.
  const double k2 = ux * ux + uy * uy;
  const ArcCoefficients c = Coefficients(sigma * sigma * k2);
  *p = ArcPosition(ux, uy, sigma, c);
  *t = Vec3(ux * sigma * c.f1, uy * sigma * c.f1, 1 - sigma * sigma * k2 * c.f2);
}

Mat3 BaseRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

void UpdateKinematics(const RobotModel& model, const VecQ& q, KinematicsWorkspace* ws) {
  const int n = model.num_segments();
  ws->num_segments = n;
  const Mat3 Rz = Eigen::AngleAxisd(q[5], Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Rzy = Rz * Eigen::AngleAxisd(q[4], Vec3::UnitY()).toRotationMatrix();
  ws->frame_R[0] = Rzy * Eigen::AngleAxisd(q[3], Vec3::UnitX()).toRotationMatrix();
  ws->frame_o[0] = Vec3(q[0], q[1], q[2]);
  ws->base_axes = {Rzy.col(0), Rz.col(1), Vec3::UnitZ()};

  for (int i = 0; i < n; ++i) {
    const Vec3 l(q[TendonIndex(i, 0)], q[TendonIndex(i, 1)], q[TendonIndex(i, 2)]);
    const SegmentShape sh = ShapeFromTendons(model.segments[i], l, &ws->d_shape[i]);
    ws->shape[i] = sh;
    const ArcCoefficients c = Coefficients(sh.s * sh.s * (sh.ux * sh.ux + sh.uy * sh.uy));
    const Vec3 w(-sh.s * sh.uy, sh.s * sh.ux, 0);
    const Mat3& Rw = ws->frame_R[i];
    ws->frame_o[i + 1] = ws->frame_o[i] + Rw * ArcPosition(sh.ux, sh.uy, sh.s, c);
    ws->frame_R[i + 1] = Rw * ArcRotation(w, c);

    // Columns: dp/dl = dp/d(ux,uy,s) * d(ux,uy,s)/dl; dw/dl from w = s(-uy, ux, 0).
    const Mat3 dp = Rw * ArcPositionDerivative(sh.ux, sh.uy, sh.s, c) * ws->d_shape[i];
    Mat3 dw_dshape;
    dw_dshape << 0, -sh.s, -sh.uy, sh.s, 0, sh.ux, 0, 0, 0;
    const Mat3 dw = Rw * LeftJacobian(w, c) * dw_dshape * ws->d_shape[i];
    for (int j = 0; j < 3; ++j) {
      ws->A[i][j] = dp.col(j);
      ws->B[i][j] = dw.col(j);
    }
  }
}

Vec3 PointPosition(const KinematicsWorkspace& ws, int segment, double xi) {
  const SegmentShape& sh = ws.shape[segment];
  Vec3 p;
  ArcTransform(sh.ux, sh.uy, xi * sh.s, &p, nullptr);
  return ws.frame_o[segment] + ws.frame_R[segment] * p;
}

Iso3 PointFrame(const KinematicsWorkspace& ws, int segment, double xi) {
  const SegmentShape& sh = ws.shape[segment];
  Vec3 p;
  Mat3 R;
  ArcTransform(sh.ux, sh.uy, xi * sh.s, &p, &R);
  Iso3 T = Iso3::Identity();
  T.linear() = ws.frame_R[segment] * R;
  T.translation() = ws.frame_o[segment] + ws.frame_R[segment] * p;
  return T;
}

void PointJacobian(const RobotModel& model, const KinematicsWorkspace& ws, int segment, double xi,
                   Vec3* position, Jac3* jacobian) {
  const SegmentShape& sh = ws.shape[segment];
  const double sigma = xi * sh.s;
  const ArcCoefficients c = Coefficients(sigma * sigma * (sh.ux * sh.ux + sh.uy * sh.uy));
  const Mat3& Rk = ws.frame_R[segment];
  const Vec3 x = ws.frame_o[segment] + Rk * ArcPosition(sh.ux, sh.uy, sigma, c);
  if (position) *position = x;
  if (!jacobian) return;

  Jac3& J = *jacobian;
  J.resize(3, model.dof());
  J.leftCols<3>().setIdentity();
  const Vec3 r0 = x - ws.frame_o[0];
  for (int a = 0; a < 3; ++a) J.col(3 + a) = ws.base_axes[a].cross(r0);
  for (int i = 0; i < segment; ++i) {
    const Vec3 r = x - ws.frame_o[i + 1];
    for (int j = 0; j < 3; ++j) J.col(TendonIndex(i, j)) = ws.A[i][j] + ws.B[i][j].cross(r);
  }
  // The point's own segment: sigma = xi * s, so d sigma / d l_j = xi / 3.
  Mat3 dshape = ws.d_shape[segment];
  dshape.row(2) *= xi;
  const Mat3 dp = Rk * ArcPositionDerivative(sh.ux, sh.uy, sigma, c) * dshape;
  for (int j = 0; j < 3; ++j) J.col(TendonIndex(segment, j)) = dp.col(j);
  for (int i = segment + 1; i < ws.num_segments; ++i) {
    for (int j = 0; j < 3; ++j) J.col(TendonIndex(i, j)).setZero();
  }
}

void SampleBackbone(const KinematicsWorkspace& ws, int per_segment, std::vector<Vec3>* points) {
  points->clear();
  points->push_back(ws.frame_o[0]);
  for (int i = 0; i < ws.num_segments; ++i) {
    for (int k = 1; k <= per_segment; ++k) {
      points->push_back(PointPosition(ws, i, static_cast<double>(k) / per_segment));
    }
  }
}

Vec3 TipPosition(const RobotModel& model, const VecQ& q) {
  KinematicsWorkspace ws;
  UpdateKinematics(model, q, &ws);
  return ws.frame_o[model.num_segments()];
}

}  // namespace tendril
