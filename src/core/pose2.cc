#include "omninav/core/pose2.h"

#include <cmath>

namespace omninav {

double NormalizeAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p_b) const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {x + c * p_b.x() - s * p_b.y(), y + s * p_b.x() + c * p_b.y()};
}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::operator*(const Pose2& b_T_c) const {
  const Eigen::Vector2d t = (*this) * b_T_c.translation();
  return {t.x(), t.y(), NormalizeAngle(theta + b_T_c.theta)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, NormalizeAngle(-theta)};
}

Pose2 Between(const Pose2& a_T_b, const Pose2& a_T_c) { return a_T_b.inverse() * a_T_c; }

Pose2 Interpolate(const Pose2& p0, const Pose2& p1, double alpha) {
  const double dtheta = NormalizeAngle(p1.theta - p0.theta);
  return {p0.x + alpha * (p1.x - p0.x), p0.y + alpha * (p1.y - p0.y),
          NormalizeAngle(p0.theta + alpha * dtheta)};
}

}  // namespace omninav
