#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "omninav/core/pose2.h"
#include "omninav/core/trajectory.h"

namespace omninav {

// Error figures of an estimated 2D trajectory against a reference, both given as poses
// world_T_robot of their own world frames, time-associated by index: estimate[i] and
// reference[i] are the robot at the same moment, and both have the same length (asserted).
// Time stamps are not consulted (the Trajectory overloads take the poses in order).

// The rigid 2D transform (rotation and translation, no scale) that best maps the estimated
// positions onto the reference ones in the least-squares sense:
//   argmin over (R, t) of sum_i |R p_i + t - q_i|^2,  p_i = estimate[i], q_i = reference[i].
// Closed form (Umeyama / Horn without scale, written for the plane): with the centroids
// p_mean, q_mean and the centred positions p'_i = p_i - p_mean, q'_i = q_i - q_mean,
//   angle = atan2(sum_i p'_i x q'_i, sum_i p'_i . q'_i),  t = q_mean - R(angle) p_mean,
// which is the SVD solution of the 2 x 2 cross-covariance with det(R) = +1. Headings do not
// take part. Returns reference_T_estimate (applied to the estimate's poses on the left); the
// identity for fewer than two poses or when every position coincides (rotation undefined:
// the translation alone is fitted).
Pose2 AlignTrajectories(const std::vector<Pose2>& estimate, const std::vector<Pose2>& reference);

// Absolute trajectory error: the root mean square position error after that alignment,
//   ATE = sqrt(1/n sum_i |R p_i + t - q_i|^2)  (m).
struct AbsoluteTrajectoryError {
  double rmse_m = 0.0;
  Pose2 reference_T_estimate;  // the alignment applied
  long count = 0;              // poses compared
};

// std::nullopt when the trajectories are empty.
std::optional<AbsoluteTrajectoryError> ComputeAte(const std::vector<Pose2>& estimate,
                                                  const std::vector<Pose2>& reference);
std::optional<AbsoluteTrajectoryError> ComputeAte(const Trajectory& estimate,
                                                  const Trajectory& reference);

// Relative pose error over a travelled distance D: for every pose i, j(i) is the first index
// j > i at which the reference's path length from i (the sum of |q_{k+1} - q_k| for k in
// [i, j)) reaches D. The error of that pair is
//   E_i = Between(Between(ref_i, ref_j), Between(est_i, est_j))
// (the estimated motion seen from the reference motion: zero when they agree). The figures
// are the means over every i that has such a j:
//   translation = 1/m sum_i |t(E_i)| (m),  rotation = 1/m sum_i |theta(E_i)| (rad).
// No alignment is needed: relative motions do not depend on either world frame.
struct RelativePoseError {
  double distance_m = 0.0;  // D
  double mean_translation_m = 0.0;
  double mean_rotation_rad = 0.0;
  long count = 0;  // pose pairs (i, j(i)) averaged
};

// The pairs (i, j(i)) above, in order of i. `distance_m` > 0.
std::vector<std::pair<size_t, size_t>> RpePairs(const std::vector<Pose2>& reference,
                                                double distance_m);

// std::nullopt when no pose pair is `distance_m` apart along the reference (a path shorter
// than D). `distance_m` > 0.
std::optional<RelativePoseError> ComputeRpe(const std::vector<Pose2>& estimate,
                                            const std::vector<Pose2>& reference, double distance_m);
std::optional<RelativePoseError> ComputeRpe(const Trajectory& estimate, const Trajectory& reference,
                                            double distance_m);

}  // namespace omninav
