#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/options.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/point_alignment.h"

namespace omninav::egomotion {

// A straight run of scan points (Sec. IV-B): rho = x cos(phi) + y sin(phi) in the LRF frame,
// rho >= 0, with its points, centre and end points.
struct LineFeature {
  double rho = 0.0;
  double phi = 0.0;
  Eigen::Vector2d center{0.0, 0.0};
  Eigen::Vector2d first{0.0, 0.0};
  Eigen::Vector2d last{0.0, 0.0};
  Points2 points;
  double rms_m = 0.0;  // residual of the total-least-squares fit
};

std::vector<LineFeature> ExtractLines(const LaserRecord& scan, const LrfConfig& lrf,
                                      const LineOptions& options = {});

// Corners (Sec. IV-A: where two fitted lines meet): consecutive lines in scan order whose end
// points are close and whose directions differ, as the intersection of their equations.
// Occlusion edges are not corners: a line ending at a range jump has no neighbour there.
Points2 ExtractCorners(const std::vector<LineFeature>& lines, const CornerOptions& options = {});

// Pairs (prev index, cur index): centres near enough and directions close enough once the
// current line is moved by the guess prev_T_cur (Sec. IV-B); each line used once.
std::vector<std::pair<int, int>> MatchLines(const std::vector<LineFeature>& prev,
                                            const std::vector<LineFeature>& cur, const Pose2& guess,
                                            const LineMatchOptions& options = {});

// The motion minimising eq. (11), S_p + S_l, by the paper's two steps: the rotation as the
// mean of the point rotation and the matched lines' direction differences, weighted by their
// numbers of LRF points; then the translation, which for a fixed rotation is the exact
// solution of a 2x2 linear system (the paper searches a grid). The system's smaller
// eigenvalue tells whether the translation is observable (a corridor's parallel lines leave
// the direction along them free).
struct CombinedEstimate {
  Pose2 prev_T_cur;
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();  // of the translation
  bool degenerate = false;
  Eigen::Vector2d free_direction{0.0, 0.0};  // unit vector, when degenerate
};

std::optional<CombinedEstimate> EstimateCombined(const Points2& prev_points,
                                                 const Points2& cur_points,
                                                 const std::optional<double>& point_rotation,
                                                 const std::vector<LineFeature>& prev_lines,
                                                 const std::vector<LineFeature>& cur_lines,
                                                 const std::vector<std::pair<int, int>>& line_pairs,
                                                 double degenerate_ratio = 0.05);

// Eq. (11) at a motion, for tests and the grid search.
double SumSquares(const Points2& prev_points, const Points2& cur_points,
                  const std::vector<LineFeature>& prev_lines,
                  const std::vector<LineFeature>& cur_lines,
                  const std::vector<std::pair<int, int>>& line_pairs, const Pose2& prev_T_cur);

}  // namespace omninav::egomotion
