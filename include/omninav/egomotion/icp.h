#pragma once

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

}  // namespace omninav::egomotion
