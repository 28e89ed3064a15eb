#include "omninav/stereo/omni_stereo_model.h"

#include <cmath>
#include <limits>

namespace omninav::stereo {

OmniStereoModel::OmniStereoModel(const StereoConfig& config)
    : config_(config), fb_(config.focal_px * config.baseline_m) {
  cos_.resize(config.width);
  sin_.resize(config.width);
  for (int c = 0; c < config.width; ++c) {
    cos_[c] = std::cos(ColumnBearing(c));
    sin_[c] = std::sin(ColumnBearing(c));
  }
  slope_.resize(config.height);
  for (int r = 0; r < config.height; ++r) slope_[r] = (config.v0_px - r) / config.focal_px;
}

double OmniStereoModel::ColumnBearing(int col) const {
  return config_.mount.yaw + 2.0 * M_PI * col / config_.width;
}

std::pair<double, double> OmniStereoModel::RhoInterval(double disparity_px, double k) const {
  const double spread = k * config_.disparity_sigma_px;
  const double near = fb_ / (disparity_px + spread);
  const double far_d = disparity_px - spread;
  const double far = far_d > 0.0 ? fb_ / far_d : std::numeric_limits<double>::infinity();
  return {near, far};
}

Eigen::Vector3d OmniStereoModel::Reproject(int row, int col, double disparity_px) const {
  const double rho = fb_ / disparity_px;
  return {config_.mount.x + rho * cos_[col], config_.mount.y + rho * sin_[col],
          config_.mount.z + rho * slope_[row]};
}

}  // namespace omninav::stereo
