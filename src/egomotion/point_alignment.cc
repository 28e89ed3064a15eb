#include "omninav/egomotion/point_alignment.h"

#include <cmath>

namespace omninav::egomotion {

std::optional<Pose2> AlignPoints(const Points2& prev, const Points2& cur) {
  const size_t n = std::min(prev.size(), cur.size());
  if (n < 2) return std::nullopt;
  // The sums [.] of eqs. (6)-(8).
  double sx0 = 0, sy0 = 0, sx1 = 0, sy1 = 0, sx0y1 = 0, sx1y0 = 0, sx0x1 = 0, sy0y1 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x0 = prev[i].x(), y0 = prev[i].y();  // X^{t-1}, Y^{t-1}
    const double x1 = cur[i].x(), y1 = cur[i].y();    // X^t, Y^t
    sx0 += x0;
    sy0 += y0;
    sx1 += x1;
    sy1 += y1;
    sx0y1 += x0 * y1;
    sx1y0 += x1 * y0;
    sx0x1 += x0 * x1;
    sy0y1 += y0 * y1;
  }
  const double N = static_cast<double>(n);
  const double num = N * sx0y1 - N * sx1y0 - sx0 * sy1 + sy0 * sx1;  // eq. (6)
  const double den = N * sx0x1 + N * sy0y1 - sx0 * sx1 - sy0 * sy1;
  if (std::fabs(num) < 1e-12 && std::fabs(den) < 1e-12) return std::nullopt;
  const double dtheta = std::atan2(num, den);
  const double c = std::cos(dtheta), s = std::sin(dtheta);
  const double dx = (sx0 - sx1 * c - sy1 * s) / N;  // eq. (7)
  const double dy = (sy0 + sx1 * s - sy1 * c) / N;  // eq. (8)
  return Pose2(dx, dy, NormalizeAngle(-dtheta));
}

std::optional<PointMatch> MatchPoints(const Points2& prev, const Points2& cur,
                                      const PointMatchOptions& options) {
  const int np = static_cast<int>(prev.size());
  const int nc = static_cast<int>(cur.size());
  const double d2 = options.match_distance_m * options.match_distance_m;
  // Inliers of a motion: each current point with its nearest previous point within
  // match_distance_m (eq. 4), each previous point used once at most.
  auto inliers = [&](const Pose2& m, std::vector<std::pair<int, int>>* out) {
    out->clear();
    std::vector<char> used(np, 0);
    for (int j = 0; j < nc; ++j) {
      const Eigen::Vector2d q = m * cur[j];
      int best = -1;
      double best_d2 = d2;
      for (int i = 0; i < np; ++i) {
        const double e = (prev[i] - q).squaredNorm();
        if (!used[i] && e < best_d2) {
          best_d2 = e;
          best = i;
        }
      }
      if (best >= 0) {
        used[best] = 1;
        out->emplace_back(best, j);
      }
    }
    return static_cast<int>(out->size());
  };

  std::optional<PointMatch> best;
  int best_count = options.min_inliers - 1;
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < np; ++a) {
    for (int b = a + 1; b < np; ++b) {
      const double dp = (prev[a] - prev[b]).norm();
      for (int i = 0; i < nc; ++i) {
        for (int j = 0; j < nc; ++j) {
          if (i == j) continue;
          // Step 1: the distances between the two points agree in both frames.
          if (std::fabs((cur[i] - cur[j]).norm() - dp) > options.pair_tolerance_m) continue;
          // Step 2: the motion of the two pairs.
          const auto m = AlignPoints({prev[a], prev[b]}, {cur[i], cur[j]});
          if (!m || m->translation().norm() > options.max_translation_m ||
              std::fabs(m->theta) > options.max_rotation_rad) {
            continue;
          }
          // Steps 3-4: count the points it brings onto a previous one.
          const int count = inliers(*m, &pairs);
          if (count > best_count) {
            best_count = count;
            best = PointMatch{*m, pairs};
          }
        }
      }
    }
  }
  if (!best) return std::nullopt;
  // Eq. (5) over all inliers, then the inliers of the refined motion.
  Points2 p, c;
  for (const auto& [i, j] : best->pairs) {
    p.push_back(prev[i]);
    c.push_back(cur[j]);
  }
  if (const auto refined = AlignPoints(p, c)) {
    std::vector<std::pair<int, int>> refined_pairs;
    if (inliers(*refined, &refined_pairs) >= static_cast<int>(best->pairs.size())) {
      best = PointMatch{*refined, refined_pairs};
    }
  }
  return best;
}

}  // namespace omninav::egomotion
