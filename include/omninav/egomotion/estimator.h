#pragma once

#include <optional>
#include <string>
#include <vector>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/icp.h"
#include "omninav/egomotion/line_features.h"
#include "omninav/egomotion/scan_features.h"

namespace omninav::egomotion {

enum class Method { kFeatures, kIcp, kHybrid };

struct EstimatorOptions {
  Method method = Method::kHybrid;
  PointFeatureOptions points;
  PointMatchOptions point_match;
  LineOptions lines;
  LineMatchOptions line_match;
  IcpOptions icp{0.3, 50, 1e-8};
  double disagreement_m = 0.10;  // hybrid: features and ICP disagree beyond these
  double disagreement_rad = 2.0 * M_PI / 180.0;
  double score_cutoff_m = 0.3;       // alignment score: mean squared nearest distance below this
  bool line_pair_hypotheses = true;  // beyond the paper: motions from pairs of lines too
};

// What produced an estimate, for reports.
struct EgoMotionEstimate {
  Pose2 prev_T_cur;    // the LRF frame's motion between the two scans
  std::string source;  // "features", "icp", "icp (features disagreed)", ...
  int point_inliers = 0;
  int line_pairs = 0;
  bool degenerate = false;
  double disagreement_m = 0.0;  // hybrid: between the feature and the ICP estimates
  double disagreement_rad = 0.0;
  double score = 0.0;  // alignment score of the kept estimate (m^2)
};

// One scan's points and features, computed once per scan.
struct ScanFeatures {
  Points2 points;
  Points2 distinct;
  std::vector<LineFeature> lines;
};
ScanFeatures ComputeFeatures(const LaserRecord& scan, const LrfConfig& lrf,
                             const EstimatorOptions& options);

// The mean squared distance from each current point, moved by prev_T_cur, to its nearest
// previous point, over the pairs closer than `cutoff_m`; and the share of such pairs.
double AlignmentScore(const Points2& prev, const Points2& cur, const Pose2& prev_T_cur,
                      double cutoff_m, double* inlier_share = nullptr);

// The motion between two scans by the chosen method (Sec. IV and the ICP cross-check).
// std::nullopt when the features find nothing and the method is `features`.
std::optional<EgoMotionEstimate> EstimateMotion(const ScanFeatures& prev, const ScanFeatures& cur,
                                                const EstimatorOptions& options = {});

}  // namespace omninav::egomotion
