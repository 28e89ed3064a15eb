#pragma once

#include <Eigen/Core>

#include "omninav/core/pose2.h"
#include "omninav/egomotion/point_alignment.h"

namespace omninav::egomotion {

struct IcpOptions {
  double max_correspondence_m = 0.5;
  int max_iterations = 50;
  double transformation_epsilon = 1e-8;
};

struct IcpResult {
  Pose2 prev_T_cur;
  bool converged = false;
  double fitness = 0.0;  // PCL's mean squared distance of the correspondences (m^2)
};

// PCL's IterativeClosestPoint with a 2D transformation estimate (TransformationEstimation2D)
// on raw scan points, from `initial` (prev_T_cur).
IcpResult IcpAlign(const Points2& prev, const Points2& cur, const Pose2& initial,
                   const IcpOptions& options = {});

struct PointToLineOptions {
  double max_distance_m = 0.2;  // nearest previous point within this, else no correspondence
  int iterations = 15;
  double cauchy_m = 0.05;  // robust weight 1 / (1 + (r / c)^2): clutter and people count less
};

// A 2D point-to-line ICP (Gauss-Newton on the distances of the current points to the lines
// through their nearest previous point's neighbourhood): unlike point-to-point ICP it does
// not drag the samples along walls, which biases rotation. `prev` in scan order. `hessian`,
// when given, receives the weighted J^T J of the last iteration over (x, y, theta): its
// inverse times the range noise variance is the estimate's covariance, and a small
// eigenvalue a direction the scans do not fix (a corridor). `used` receives the number of
// points that took part.
Pose2 RefinePointToLine(const Points2& prev, const Points2& cur, const Pose2& start,
                        const PointToLineOptions& options = {}, Eigen::Matrix3d* hessian = nullptr,
                        int* used = nullptr);

}  // namespace omninav::egomotion
