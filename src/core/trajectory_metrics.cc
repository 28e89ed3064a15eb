#include "omninav/core/trajectory_metrics.h"

#include <cassert>
#include <cmath>

namespace omninav {
namespace {

std::vector<Pose2> PosesOf(const Trajectory& t) {
  std::vector<Pose2> out;
  out.reserve(t.size());
  for (const StampedPose& p : t.poses()) out.push_back(p.pose);
  return out;
}

}  // namespace

Pose2 AlignTrajectories(const std::vector<Pose2>& estimate, const std::vector<Pose2>& reference) {
  assert(estimate.size() == reference.size());
  const size_t n = estimate.size();
  if (n == 0) return Pose2();
  Eigen::Vector2d p_mean = Eigen::Vector2d::Zero(), q_mean = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    p_mean += estimate[i].translation();
    q_mean += reference[i].translation();
  }
  p_mean /= static_cast<double>(n);
  q_mean /= static_cast<double>(n);
  // The 2 x 2 cross-covariance reduced to the two numbers a rotation in the plane depends on.
  double dot = 0.0, cross = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = estimate[i].translation() - p_mean;
    const Eigen::Vector2d q = reference[i].translation() - q_mean;
    dot += p.dot(q);
    cross += p.x() * q.y() - p.y() * q.x();
  }
  const double angle = dot == 0.0 && cross == 0.0 ? 0.0 : std::atan2(cross, dot);
  const Eigen::Vector2d t = q_mean - Pose2(0.0, 0.0, angle).rotation() * p_mean;
  return Pose2(t.x(), t.y(), angle);
}

std::optional<AbsoluteTrajectoryError> ComputeAte(const std::vector<Pose2>& estimate,
                                                  const std::vector<Pose2>& reference) {
  assert(estimate.size() == reference.size());
  if (estimate.empty()) return std::nullopt;
  AbsoluteTrajectoryError ate;
  ate.reference_T_estimate = AlignTrajectories(estimate, reference);
  ate.count = static_cast<long>(estimate.size());
  double sum2 = 0.0;
  for (size_t i = 0; i < estimate.size(); ++i) {
    sum2 += (ate.reference_T_estimate * estimate[i].translation() - reference[i].translation())
                .squaredNorm();
  }
  ate.rmse_m = std::sqrt(sum2 / static_cast<double>(ate.count));
  return ate;
}

std::optional<AbsoluteTrajectoryError> ComputeAte(const Trajectory& estimate,
                                                  const Trajectory& reference) {
  return ComputeAte(PosesOf(estimate), PosesOf(reference));
}

std::vector<std::pair<size_t, size_t>> RpePairs(const std::vector<Pose2>& reference,
                                                double distance_m) {
  assert(distance_m > 0.0);
  const size_t n = reference.size();
  // along[k]: the reference's path length from pose 0 to pose k.
  std::vector<double> along(n, 0.0);
  for (size_t k = 1; k < n; ++k) {
    along[k] = along[k - 1] + (reference[k].translation() - reference[k - 1].translation()).norm();
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    // j(i) never decreases with i: path length only grows.
    if (j <= i) j = i + 1;
    while (j < n && along[j] - along[i] < distance_m) ++j;
    if (j >= n) break;  // no later pose is far enough, nor for any later i
    pairs.emplace_back(i, j);
  }
  return pairs;
}

std::optional<RelativePoseError> ComputeRpe(const std::vector<Pose2>& estimate,
                                            const std::vector<Pose2>& reference,
                                            double distance_m) {
  assert(estimate.size() == reference.size());
  RelativePoseError rpe;
  rpe.distance_m = distance_m;
  double sum_t = 0.0, sum_r = 0.0;
  for (const auto& [i, j] : RpePairs(reference, distance_m)) {
    const Pose2 error =
        Between(Between(reference[i], reference[j]), Between(estimate[i], estimate[j]));
    sum_t += error.translation().norm();
    sum_r += std::fabs(NormalizeAngle(error.theta));
    ++rpe.count;
  }
  if (rpe.count == 0) return std::nullopt;
  rpe.mean_translation_m = sum_t / static_cast<double>(rpe.count);
  rpe.mean_rotation_rad = sum_r / static_cast<double>(rpe.count);
  return rpe;
}

std::optional<RelativePoseError> ComputeRpe(const Trajectory& estimate, const Trajectory& reference,
                                            double distance_m) {
  return ComputeRpe(PosesOf(estimate), PosesOf(reference), distance_m);
}

}  // namespace omninav
