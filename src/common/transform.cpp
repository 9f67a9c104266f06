#include "marsupial_explorer/common/transform.h"

#include <cmath>
#include <stdexcept>

namespace me {

Transform makeTransform(const Vec3d& translation, const Quatd& rotation) {
  const double n = rotation.norm();
  if (!std::isfinite(n) || n < 1e-12) {
    throw std::invalid_argument("makeTransform: quaternion has zero or non-finite norm");
  }
  Transform T = Transform::Identity();
  T.linear() = Quatd(rotation.coeffs() / n).toRotationMatrix();
  T.translation() = translation;
  return T;
}

Transform makeTransformXyzYaw(double x, double y, double z, double yaw) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3d::UnitZ()).toRotationMatrix();
  T.translation() = Vec3d(x, y, z);
  return T;
}

double yawOf(const Transform& T) {
  const Vec3d x_axis = T.linear().col(0);
  return std::atan2(x_axis.y(), x_axis.x());
}

double wrapAngle(double angle_rad) {
  double a = std::fmod(angle_rad + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

bool isValidTransform(const Transform& T, double tolerance) {
  if (!T.matrix().allFinite()) return false;
  const Mat3d R = T.linear();
  if (!(R * R.transpose()).isApprox(Mat3d::Identity(), tolerance)) return false;
  if (std::abs(R.determinant() - 1.0) > tolerance) return false;
  const Eigen::RowVector4d last = T.matrix().row(3);
  return last.isApprox(Eigen::RowVector4d(0, 0, 0, 1), tolerance);
}

Transform interpolate(const Transform& T_a, const Transform& T_b, double t) {
  const Quatd q_a(T_a.linear());
  const Quatd q_b(T_b.linear());
  Transform T = Transform::Identity();
  T.linear() = q_a.slerp(t, q_b).toRotationMatrix();
  T.translation() = (1.0 - t) * T_a.translation() + t * T_b.translation();
  return T;
}

double rotationDistance(const Transform& T_a, const Transform& T_b) {
  const Eigen::AngleAxisd aa(T_a.linear().transpose() * T_b.linear());
  return std::abs(aa.angle());
}

}  // namespace me
