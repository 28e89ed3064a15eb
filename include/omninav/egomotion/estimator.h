#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/options.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/correlative.h"
#include "omninav/egomotion/icp.h"
#include "omninav/egomotion/line_features.h"
#include "omninav/egomotion/local_map.h"
#include "omninav/egomotion/scan_features.h"

namespace omninav::egomotion {

// EstimatorOptions, Method, OdometryUse: core/options.h (configuration egomotion).

// What produced an estimate, for reports.
struct EgoMotionEstimate {
  Pose2 prev_T_cur;    // the LRF frame's motion between the two scans
  std::string source;  // "features", "icp", "correlative", ... (+ " + odometry" when fused)
  int point_inliers = 0;
  int line_pairs = 0;
  bool degenerate = false;         // the scans leave a direction free (eq. 11 or the refinement)
  bool odometry_filled = false;    // that direction, or the whole motion, came from odometry
  bool odometry_rejected = false;  // fusion refused: odometry disagreed with the scans
  double disagreement_m = 0.0;     // hybrid: between the feature estimate and the result
  double disagreement_rad = 0.0;
  double score = 0.0;     // mean likelihood of the kept estimate's alignment, in [0, 1]
  long search_nodes = 0;  // correlative search: nodes scored
  // EgoMotionTracker: the scan-to-scan motion before the local map refined it, and how.
  Pose2 scan_to_scan;
  bool map_matched = false;  // the local map moved the pose (prev_T_cur is then the result)
  double map_correction_m = 0.0;
  double map_correction_rad = 0.0;
  double map_score = 0.0;  // mean likelihood against the local map of the final pose
  // The local map's information over the final pose (x, y, theta of world_T_lrf) when it
  // matched: MapMatch::hessian over scan_sigma_m^2.
  Eigen::Matrix3d map_information = Eigen::Matrix3d::Zero();
  // The scans' information over the scan-to-scan motion (x, y, theta of prev_T_cur): the
  // point-to-line refinement's J^T J over scan_sigma_m^2, a direction they do not fix left
  // out; zero when nothing was refined or the estimate is in doubt (Disagrees).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
};

// One scan's points and features, computed once per scan; `grid` is its likelihood field
// for the correlative search and the alignment score, `sparse` its thinned points (what is
// searched and scored against the previous scan's grid), `target` its points with normals
// for the point-to-line refinement of the next scan against it.
struct ScanFeatures {
  Points2 points;
  Points2 sparse;
  Points2 distinct;  // point features: legs, then corners
  std::vector<LineFeature> lines;
  std::shared_ptr<const LikelihoodGrid> grid;
  std::shared_ptr<const LineTarget> target;
};
ScanFeatures ComputeFeatures(const LaserRecord& scan, const LrfConfig& lrf,
                             const EstimatorOptions& options);

// Whether the features' estimate and PCL ICP's disagreed beyond options.disagreement_m or
// options.disagreement_rad (EgoMotionEstimate::disagreement_m, disagreement_rad).
// The covariance over (x, y, theta) of an odometry step, growing with the step from the
// noise's per-step floors (what fusion and its gate assume of one reading).
Eigen::Matrix3d OdometryCovariance(const Pose2& step, const OdometryNoise& noise);
// The same without the floors: how a pose's uncertainty grows with the motion (none while the
// robot stands).
Eigen::Matrix3d OdometryDrift(const Pose2& step, const OdometryNoise& noise);

bool Disagrees(const EgoMotionEstimate& e, const EstimatorOptions& options);

// Where the estimator runs, for what OdometryUse::kAuto means there: fuse on a robot (navigate,
// the ROS node); fill for a recorded log's map (build): the scans decide, odometry only along
// a direction they leave free (a corridor's length); none where the paper's scan-to-scan
// estimator is evaluated (`omninav egomotion`). The other values stay as they are; without
// odometry records every value is none.
enum class TrackingSite { kRobot, kLog, kScanToScanEvaluation };
OdometryUse ResolveOdometry(OdometryUse use, TrackingSite site);

// The motion between two scans by the chosen method (Sec. IV and the ICP cross-check).
// `odometry` is the LRF frame's motion by odometry, used only with OdometryUse::kFuse.
// std::nullopt when nothing could be estimated (the method is `features` and the features
// find nothing, and there is no odometry to fall back on).
std::optional<EgoMotionEstimate> EstimateMotion(const ScanFeatures& prev, const ScanFeatures& cur,
                                                const EstimatorOptions& options = {},
                                                const std::optional<Pose2>& odometry = {});

}  // namespace omninav::egomotion
