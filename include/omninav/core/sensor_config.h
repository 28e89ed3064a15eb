#pragma once

#include <cmath>

#include "omninav/core/pose2.h"

namespace omninav {

// The robot's body, as it matters for safety.
struct RobotConfig {
  double radius_m = 0.30;  // circular footprint
  double height_m = 1.10;  // tallest part; obstacles entirely above it do not block
};

// A planar laser range finder.
struct LrfConfig {
  Mount mount{0.20, 0.0, 0.35, 0.0};
  double angle_min_rad = -M_PI / 2.0;  // bearing of beam 0 in the sensor frame
  double angle_increment_rad = M_PI / 180.0;
  int beams = 181;
  double range_max_m = 30.0;  // a reading <= 0, >= range_max, NaN or inf is "no return"
  double range_sigma_m = 0.01;

  double BeamBearing(int i) const { return angle_min_rad + i * angle_increment_rad; }
  bool IsReturn(double range_m) const {
    return std::isfinite(range_m) && range_m > 0.0 && range_m < range_max_m;
  }
};

// A vertically aligned omnidirectional stereo pair producing panoramic disparity images.
//
// Column c looks along bearing mount.yaw + 2*pi*c/width (counter-clockwise), row r at
// elevation atan((v0 - r) / focal), row 0 highest. The upper viewpoint is `baseline`
// straight above the reference (lower) one, so a point at horizontal distance rho from
// the common axis has disparity d = focal * baseline / rho.
// What a log's stereo records carry: disparity images (STEREO), or the panoramic image
// pairs that omninav's matcher turns into disparities (STEREO_PAIR).
enum class StereoInput { kDisparity, kImages };

struct StereoConfig {
  Mount mount{0.0, 0.0, 1.00, 0.0};  // the reference (lower) viewpoint
  int width = 360;
  int height = 50;
  double focal_px = 60.0;
  double v0_px = 24.5;
  double baseline_m = 0.25;
  double disparity_scale = 256.0;  // PNG value = round(disparity_px * scale); 0 = no match
  double disparity_sigma_px = 0.3;
  double min_disparity_px = 1.0;  // the matcher's search range
  double max_disparity_px = 40.0;
  // kImages: disparity_sigma_px is not the log's to state; the mapper takes the configured
  // matcher's (StereoMatcherOptions::disparity_sigma_px).
  StereoInput input = StereoInput::kDisparity;
};

// Everything in a log's sensors.yaml.
struct SensorConfig {
  RobotConfig robot;
  LrfConfig lrf;
  StereoConfig stereo;
  bool has_stereo = true;  // false for LRF-only logs (Carmen)
};

}  // namespace omninav
