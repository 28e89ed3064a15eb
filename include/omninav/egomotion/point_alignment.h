#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"

namespace omninav::egomotion {

using Points2 = std::vector<Eigen::Vector2d>;

// The rigid motion prev_T_cur that minimises sum_i |prev_i - prev_T_cur * cur_i|^2 over
// corresponding points: the closed form of eqs. (5)-(8). The paper writes the transform of
// a current point into the previous frame as M(dtheta) X^t + (dx, dy) with
// M = [[cos, sin], [-sin, cos]], i.e. prev_T_cur = Pose2(dx, dy, -dtheta) in omninav's
// convention. std::nullopt for fewer than two pairs or coincident points.
std::optional<Pose2> AlignPoints(const Points2& prev, const Points2& cur);

struct PointMatch {
  Pose2 prev_T_cur;
  std::vector<std::pair<int, int>> pairs;  // (prev index, cur index) of the inliers
};

// The paper's RANSAC-like search (Sec. IV-A), testing every pair of candidate pairs: the
// motion of two pairs whose inter-point distances agree (closed form), scored by how many
// current points then find a previous point within match_distance_m (eq. 4); the best is
// refined over all its inliers. std::nullopt when no motion has min_inliers.
std::optional<PointMatch> MatchPoints(const Points2& prev, const Points2& cur,
                                      const PointMatchOptions& options = {});

}  // namespace omninav::egomotion
