#include "omninav/sim/path_follower.h"

#include <algorithm>
#include <cmath>

namespace omninav::sim {

PathFollower::PathFollower(const Eigen::Vector2d& start,
                           const std::vector<Eigen::Vector2d>& waypoints,
                           const SimulatorOptions& options)
    : path_(waypoints), options_(options) {
  const bool loop = !path_.empty() && (path_.back() - start).norm() < options_.goal_tolerance_m;
  if (path_.size() == 1 || loop) path_.insert(path_.begin(), start);
}

std::optional<Twist> PathFollower::Command(const Pose2& pose, double dt_s) {
  if (path_.empty()) return std::nullopt;
  const Eigen::Vector2d p = pose.translation();
  const size_t last = path_.size() - 2;  // index of the last segment

  // Advance along the path: project onto the current segment, step on when past its end.
  while (segment_ < last) {
    const Eigen::Vector2d a = path_[segment_];
    const Eigen::Vector2d b = path_[segment_ + 1];
    const double len2 = (b - a).squaredNorm();
    const double u = len2 > 0.0 ? (p - a).dot(b - a) / len2 : 1.0;
    if (u < 1.0 && (b - p).norm() > options_.lookahead_m) break;
    ++segment_;
  }
  // The end counts only from the last segment: a loop's end is at its start.
  const double to_end = (path_.back() - p).norm();
  if (segment_ == last && to_end < options_.goal_tolerance_m) return std::nullopt;
  // The distance left along the path, for slowing down at the end.
  double remaining_path = segment_ == last ? to_end : (path_[segment_ + 1] - p).norm();
  for (size_t k = segment_ + 1; k < last + 1; ++k)
    remaining_path += (path_[k + 1] - path_[k]).norm();

  // The lookahead point: walk `lookahead_m` along the path from the projection.
  const Eigen::Vector2d a = path_[segment_];
  const Eigen::Vector2d b = path_[segment_ + 1];
  const double len = (b - a).norm();
  double u = len > 0.0 ? std::clamp((p - a).dot(b - a) / (len * len), 0.0, 1.0) : 1.0;
  double remaining = options_.lookahead_m;
  Eigen::Vector2d q = a + u * (b - a);
  size_t k = segment_;
  Eigen::Vector2d target = q;
  while (true) {
    const Eigen::Vector2d next = path_[k + 1];
    const double d = (next - q).norm();
    if (d >= remaining || k == last) {
      target = d > 0.0 ? q + (next - q) * std::min(1.0, remaining / d) : next;
      break;
    }
    remaining -= d;
    q = next;
    ++k;
  }
  const Eigen::Vector2d local = pose.inverse() * target;
  const double alpha = std::atan2(local.y(), local.x());
  const double dist = std::max(local.norm(), 1e-6);
  Twist cmd;
  if (std::fabs(alpha) > M_PI / 3.0) {
    // Turn on the spot towards the path first.
    cmd.v_mps = 0.0;
    cmd.omega_rps = std::copysign(options_.max_turn_rate_rps, alpha);
  } else {
    double v = std::min(options_.speed_mps, std::max(0.05, remaining_path));
    double omega = 2.0 * v * std::sin(alpha) / dist;
    if (std::fabs(omega) > options_.max_turn_rate_rps) {
      v *= options_.max_turn_rate_rps / std::fabs(omega);
      omega = std::copysign(options_.max_turn_rate_rps, omega);
    }
    cmd.v_mps = v;
    cmd.omega_rps = omega;
  }
  constexpr double kMaxAccel = 0.5;  // m/s^2
  cmd.v_mps = std::clamp(cmd.v_mps, v_prev_ - kMaxAccel * dt_s, v_prev_ + kMaxAccel * dt_s);
  v_prev_ = cmd.v_mps;
  return cmd;
}

Pose2 IntegrateUnicycle(const Pose2& pose, const Twist& twist, double dt_s) {
  const double dtheta = twist.omega_rps * dt_s;
  const double ds = twist.v_mps * dt_s;
  // Chord of the arc: length 2 R sin(dtheta/2) at half the heading change.
  const double chord = std::fabs(dtheta) < 1e-9 ? ds : 2.0 * ds / dtheta * std::sin(0.5 * dtheta);
  return pose * Pose2(chord * std::cos(0.5 * dtheta), chord * std::sin(0.5 * dtheta), dtheta);
}

}  // namespace omninav::sim
