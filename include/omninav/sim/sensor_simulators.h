#pragma once

#include <random>

#include "omninav/core/options.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/stereo/omni_stereo_model.h"

namespace omninav::sim {

// A planar LRF: ray cast in its scan plane, Gaussian range noise (range_sigma), range_max
// written for "no return", and a small share of beams with no return.
class LrfSimulator {
 public:
  LrfSimulator(const RayCaster& caster, const LrfConfig& config, const SimulatorOptions& options,
               uint64_t seed);
  LaserRecord Scan(double time_s, const Pose2& world_T_robot);

 private:
  const RayCaster& caster_;
  LrfConfig config_;
  SimulatorOptions options_;
  std::mt19937_64 rng_;
  std::vector<RayCaster::Crossing> crossings_;
};

// The omnidirectional stereo: for each pixel the line of sight from the reference
// viewpoint to the first surface; disparity focal*baseline/rho plus Gaussian noise,
// quantised by disparity_scale. No match (0) for textureless surfaces, disparities outside
// [min_disparity, max_disparity], points the upper viewpoint cannot see, rays that hit
// nothing, and a random dropout; a small share of pixels are outliers.
class StereoSimulator {
 public:
  StereoSimulator(const RayCaster& caster, const StereoConfig& config,
                  const SimulatorOptions& options, uint64_t seed);
  StereoRecord Frame(double time_s, const Pose2& world_T_robot);

 private:
  const RayCaster& caster_;
  stereo::OmniStereoModel model_;
  SimulatorOptions options_;
  std::mt19937_64 rng_;
  std::vector<RayCaster::Crossing> crossings_;
};

// Wheel odometry: integrates the true motion with a systematic scale error and heading
// drift, and random walks proportional to the distance driven and the angle turned, so
// that dead reckoning drifts the way real odometry does.
class OdometrySimulator {
 public:
  OdometrySimulator(const Pose2& start, const SimulatorOptions& options, uint64_t seed);
  // Advances by the true motion from `truth_before` to `truth_after`. With
  // `stuck_left_wheel_track_m` > 0 the left wheel's encoder does not count (a stuck wheel
  // fault; the value is the distance between the wheels).
  void Step(const Pose2& truth_before, const Pose2& truth_after,
            double stuck_left_wheel_track_m = 0.0);
  const Pose2& odom_T_robot() const { return pose_; }

 private:
  SimulatorOptions options_;
  std::mt19937_64 rng_;
  Pose2 pose_;
};

}  // namespace omninav::sim
