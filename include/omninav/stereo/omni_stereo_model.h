#pragma once

#include <cmath>
#include <limits>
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
  double ColumnBearing(int col) const {
    return config_.mount.yaw + 2.0 * M_PI * col / config_.width;
  }
  double ColumnCos(int col) const { return cos_[col]; }
  double ColumnSin(int col) const { return sin_[col]; }
  // dz / drho of the line of sight of row `row`: (v0 - row) / focal.
  double RowSlope(int row) const { return slope_[row]; }
  // The disparity of the floor seen along row `row`'s line of sight (one looking down):
  // DisparityFromRho(mount.z / -RowSlope(row)), kept per row.
  double FloorDisparity(int row) const { return floor_disparity_[row]; }

  double RhoFromDisparity(double disparity_px) const { return fb_ / disparity_px; }
  double DisparityFromRho(double rho_m) const { return fb_ / rho_m; }
  // The range interval of a measured disparity, from d + k*sigma (near) to d - k*sigma
  // (far); the far end is infinite when d - k*sigma reaches zero.
  // (Inline, as the rest: called for every pixel of every frame.)
  std::pair<double, double> RhoInterval(double disparity_px, double k) const {
    const double spread = k * config_.disparity_sigma_px;
    const double near = fb_ / (disparity_px + spread);
    const double far_d = disparity_px - spread;
    const double far = far_d > 0.0 ? fb_ / far_d : std::numeric_limits<double>::infinity();
    return {near, far};
  }

  // The point seen at (row, col) with `disparity_px`, in the robot frame (m).
  Eigen::Vector3d Reproject(int row, int col, double disparity_px) const {
    const double rho = fb_ / disparity_px;
    return {config_.mount.x + rho * cos_[col], config_.mount.y + rho * sin_[col],
            config_.mount.z + rho * slope_[row]};
  }

 private:
  StereoConfig config_;
  double fb_ = 0.0;
  std::vector<double> cos_;
  std::vector<double> sin_;
  std::vector<double> slope_;
  std::vector<double> floor_disparity_;
};

}  // namespace omninav::stereo
