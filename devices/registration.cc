#include "devices/registration.h"

#include <Eigen/SVD>
#include <cmath>

namespace tendril::devices {

bool FitRigidTransform(const std::vector<Vec3>& from, const std::vector<Vec3>& to, RigidFit* fit,
                       std::string* error) {
  if (from.size() != to.size() || from.size() < 3) {
    *error = "registration: need at least 3 point pairs, got " + std::to_string(from.size()) +
             " and " + std::to_string(to.size());
    return false;
  }
  const double n = static_cast<double>(from.size());
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    if (!from[i].allFinite() || !to[i].allFinite()) {
      *error = "registration: pair " + std::to_string(i + 1) + " is not finite";
      return false;
    }
    ca += from[i];
    cb += to[i];
  }
  ca /= n;
  cb /= n;
  // Cross-covariance of the centred sets; its SVD gives the rotation (Kabsch).
  Mat3 H = Mat3::Zero();
  double spread = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    H += (from[i] - ca) * (to[i] - cb).transpose();
    spread += (from[i] - ca).squaredNorm();
  }
  Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 s = svd.singularValues();
  if (!(spread > 0) || s[1] <= 1e-9 * s[0] || s[0] <= 0) {
    *error = "registration: points are collinear or coincident; the rotation is undetermined";
    return false;
  }
  // Reflection guard: force det(R) = +1.
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Mat3 R = svd.matrixV() * D * svd.matrixU().transpose();
  fit->transform.setIdentity();
  fit->transform.linear() = R;
  fit->transform.translation() = cb - R * ca;
  double sum = 0;
  fit->max_error = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    const double e = (fit->transform * from[i] - to[i]).norm();
    sum += e * e;
    fit->max_error = std::max(fit->max_error, e);
  }
  fit->rms = std::sqrt(sum / n);
  return true;
}

}  // namespace tendril::devices
