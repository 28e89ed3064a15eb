#include <cmath>

#include "omninav/sim/sensor_simulators.h"

namespace omninav::sim {

OdometrySimulator::OdometrySimulator(const Pose2& start, const SimulatorOptions& options,
                                     uint64_t seed)
    : options_(options), rng_(seed), pose_(start) {}

void OdometrySimulator::Step(const Pose2& truth_before, const Pose2& truth_after,
                             double stuck_left_wheel_track_m) {
  // The true motion in the robot frame, as the wheels see it.
  Pose2 delta = Between(truth_before, truth_after);
  if (stuck_left_wheel_track_m > 0) {
    // The left encoder counts nothing: the right wheel's travel alone is read as half the
    // distance and a turn to the left.
    const double b = stuck_left_wheel_track_m;
    const double right = delta.x + delta.theta * b / 2.0;
    delta.x = right / 2.0;
    delta.theta = right / b;
  }
  if (options_.noise) {
    std::normal_distribution<double> unit(0.0, 1.0);
    const double dist = std::hypot(delta.x, delta.y);
    const double turn = std::fabs(delta.theta);
    const double scale = 1.0 + options_.odom_scale_error;
    const double ds = options_.odom_trans_sigma_per_sqrt_m * std::sqrt(dist) * unit(rng_);
    const double along = dist > 1e-12 ? ds / dist : 0.0;
    delta.x = delta.x * (scale + along);
    delta.y = delta.y * (scale + along);
    delta.theta += options_.odom_heading_drift_rad_per_m * dist +
                   options_.odom_rot_sigma_per_sqrt_rad * std::sqrt(turn) * unit(rng_) +
                   options_.odom_rot_sigma_per_sqrt_m * std::sqrt(dist) * unit(rng_);
  }
  pose_ = pose_ * delta;
}

}  // namespace omninav::sim
