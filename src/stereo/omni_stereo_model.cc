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
  floor_disparity_.resize(config.height);
  for (int r = 0; r < config.height; ++r) {
    floor_disparity_[r] = slope_[r] < 0.0 ? DisparityFromRho(config.mount.z / -slope_[r]) : 0.0;
  }
}

}  // namespace omninav::stereo
