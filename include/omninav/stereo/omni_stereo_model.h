#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/sensor_config.h"

namespace omninav::stereo {

// The geometry of the panoramic disparity image (log v1, docs/formats.md): column c looks
// along bearing yaw + 2*pi*c/width, row r at elevation atan((v0 - r) / focal), and a
// point at horizontal distance rho from the common vertical axis of the two viewpoints has
// disparity d = focal * baseline / rho.
class OmniStereoModel {
 public:
  explicit OmniStereoModel(const StereoConfig& config);

  const StereoConfig& config() const { return config_; }
  // Bearing of column `col` in the robot frame (rad).
  double ColumnBearing(int col) const;
  double ColumnCos(int col) const { return cos_[col]; }
  double ColumnSin(int col) const { return sin_[col]; }
  // dz / drho of the line of sight of row `row`: (v0 - row) / focal.
  double RowSlope(int row) const { return slope_[row]; }

  double RhoFromDisparity(double disparity_px) const { return fb_ / disparity_px; }
  double DisparityFromRho(double rho_m) const { return fb_ / rho_m; }
  // The range interval of a measured disparity, from d + k*sigma (near) to d - k*sigma
  // (far); the far end is infinite when d - k*sigma reaches zero.
  std::pair<double, double> RhoInterval(double disparity_px, double k) const;

  // The point seen at (row, col) with `disparity_px`, in the robot frame (m).
  Eigen::Vector3d Reproject(int row, int col, double disparity_px) const;

 private:
  StereoConfig config_;
  double fb_ = 0.0;
  std::vector<double> cos_;
  std::vector<double> sin_;
  std::vector<double> slope_;
};

}  // namespace omninav::stereo
