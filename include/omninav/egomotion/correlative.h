#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/egomotion/point_alignment.h"

namespace omninav::egomotion {

// Correlative scan matching (beyond the paper; in the spirit of Olson's correlative matcher
// and Cartographer's branch-and-bound search): the motion within a window that brings most
// of the current scan onto the previous one, found exhaustively, so that steps too large for
// nearest-neighbour methods (ICP, the centre-distance matching of lines) are still found.
// CorrelativeOptions: core/options.h (configuration egomotion.estimator.correlative).
// The points within max_range_m, thinned along the scan to at least search_spacing_m apart:
// near surfaces are sampled far more densely than the likelihood field needs.
Points2 ThinPoints(const Points2& points, const CorrelativeOptions& options);

// The previous scan as a likelihood field on a grid (0..255 per cell), with the pyramid of
// upper bounds the branch-and-bound search needs. Built once per scan.
class LikelihoodGrid {
 public:
  LikelihoodGrid(const Points2& points, const CorrelativeOptions& options);

  // The mean likelihood, in [0, 1], of the current points (those within max_range_m of the
  // current scan's origin) moved by prev_T_cur.
  double Score(const Points2& cur, const Pose2& prev_T_cur) const;

  bool empty() const { return levels_.empty(); }
  // Bytes held by the field and its pyramid.
  size_t memory_bytes() const {
    size_t n = 0;
    for (const auto& level : levels_) n += level.size();
    return n;
  }

  const CorrelativeOptions& options() const { return options_; }

 private:
  friend class CorrelativeSearch;
  int Fine(int x, int y) const {
    return x < 0 || y < 0 || x >= w_ || y >= h_ ? 0 : levels_[0][static_cast<size_t>(y) * w_ + x];
  }
  // The sum over `cells`, each moved by (tx, ty), of level h: the field itself at h = 0; above,
  // the bound for a fine cell shifted by any offset in [0, 2^h)^2. Nothing outside the grid.
  long SumAt(int h, const std::vector<Eigen::Array2i>& cells, int tx, int ty) const;
  Eigen::Array2i Cell(const Eigen::Vector2d& p) const;

  CorrelativeOptions options_;
  Eigen::Vector2d origin_{0.0, 0.0};
  int w_ = 0, h_ = 0;
  std::vector<int> level_w_, level_h_;
  std::vector<std::vector<uint8_t>> levels_;
};

struct CorrelativeResult {
  Pose2 prev_T_cur;
  double score = 0.0;  // mean likelihood in [0, 1]
  long nodes = 0;      // search nodes scored, for reports and benchmarks
};

// The best motion on the window's lattice round `centre` (translations in steps of the
// grid's resolution, rotations in angular steps), by branch and bound. The window's
// half-widths are the grid's options' unless given (and no wider). Only motions scoring
// above `min_score` are reported: std::nullopt when none is (or the scan is empty).
std::optional<CorrelativeResult> CorrelativeMatch(const LikelihoodGrid& grid, const Points2& cur,
                                                  const Pose2& centre, double min_score = 0.0,
                                                  double window_m = -1.0, double window_rad = -1.0);

}  // namespace omninav::egomotion
