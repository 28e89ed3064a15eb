#pragma once

#include <Eigen/Core>

namespace omninav {

// Wraps an angle to (-pi, pi].
double NormalizeAngle(double angle_rad);

// A rigid transform in the plane: frame `b` expressed in frame `a` when named
// `a_T_b`. See frames.h for the conventions.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Pose2() = default;
  Pose2(double x_m, double y_m, double theta_rad) : x(x_m), y(y_m), theta(theta_rad) {}

  Eigen::Vector2d translation() const { return {x, y}; }
  // The rotation matrix, for loops that map many points (operator* computes it per call).
  Eigen::Matrix2d rotation() const;
  // Maps a point of frame b into frame a.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p_b) const;
  // Composition a_T_c = a_T_b * b_T_c.
  Pose2 operator*(const Pose2& b_T_c) const;
  Pose2 inverse() const;
};

// The motion b_T_c that takes pose a_T_b to a_T_c (a_T_c = a_T_b * result).
Pose2 Between(const Pose2& a_T_b, const Pose2& a_T_c);

// Linear interpolation of translation and shortest-way interpolation of the angle;
// alpha in [0, 1].
Pose2 Interpolate(const Pose2& p0, const Pose2& p1, double alpha);

// A sensor mounting: position (m) and yaw (rad) of the sensor frame in the robot frame.
struct Mount {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;

  Pose2 planar() const { return {x, y, yaw}; }
};

}  // namespace omninav
