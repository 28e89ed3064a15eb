#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/correlative.h"
#include "omninav/egomotion/icp.h"
#include "omninav/egomotion/line_features.h"
#include "omninav/egomotion/local_map.h"
#include "omninav/egomotion/scan_features.h"

namespace omninav::egomotion {

// features: the paper's Sec. IV alone. icp: PCL ICP alone, from identity (or odometry).
// hybrid: the features, a correlative search that can overrule them, PCL ICP from the best,
// a point-to-line refinement, and the cross-check of features against the result.
enum class Method { kFeatures, kIcp, kHybrid };
// none: the paper's default, scans alone. fuse: odometry centres the search and is fused
// with the scan estimate by their covariances (a Kalman update); it also fills a direction
// the scans leave free.
enum class OdometryUse { kNone, kFuse };

struct OdometryNoise {
  double sigma_xy_min_m = 0.02;  // per step, and growing with the distance travelled
  double sigma_xy_per_m = 0.10;
  double sigma_theta_min_rad = 0.5 * M_PI / 180.0;
  double sigma_theta_per_rad = 0.10;
  double sigma_theta_per_m = 2.0 * M_PI / 180.0;
};

struct EstimatorOptions {
  Method method = Method::kHybrid;
  OdometryUse odometry = OdometryUse::kNone;
  PointFeatureOptions points;
  PointMatchOptions point_match;
  LineOptions lines;
  CornerOptions corners;
  bool corner_points = true;  // corners join the legs as point features
  LineMatchOptions line_match;
  // The cross-check's ICP starts near the answer and is refined point-to-line after it.
  IcpOptions icp{0.3, 20, 1e-6};
  // Method icp: PCL ICP alone, the baseline (0.5 m correspondences from identity).
  IcpOptions icp_alone{0.5, 50, 1e-8};
  // Hybrid: a feature estimate aligning this well (mean likelihood) needs no search.
  double search_skip_score = 0.9;
  CorrelativeOptions correlative;
  PointToLineOptions point_to_line;
  bool correlative_search = true;  // hybrid: the search may overrule the features
  // With odometry the search window shrinks round it to these half-widths.
  double odometry_window_m = 0.5;
  double odometry_window_rad = 15.0 * M_PI / 180.0;
  // Fusion is refused when odometry and the scans disagree beyond this chi-square (3
  // degrees of freedom, 99.9%): a wheel that slips or sticks does not drag the estimate.
  double odometry_gate_chi2 = 16.27;
  OdometryNoise odometry_noise;
  double scan_sigma_m = 0.03;    // range noise behind the scan estimate's covariance
  double disagreement_m = 0.10;  // hybrid: features and the result disagree beyond these
  double disagreement_rad = 2.0 * M_PI / 180.0;
  bool line_pair_hypotheses = true;  // beyond the paper: motions from pairs of lines too
  double degenerate_ratio = 0.05;    // smaller / larger eigenvalue of eq. (11)'s normal matrix
  // The tracker refines each scan-to-scan estimate against a local map of key scans.
  LocalMapOptions local_map;
};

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
bool Disagrees(const EgoMotionEstimate& e, const EstimatorOptions& options);

// The motion between two scans by the chosen method (Sec. IV and the ICP cross-check).
// `odometry` is the LRF frame's motion by odometry, used only with OdometryUse::kFuse.
// std::nullopt when nothing could be estimated (the method is `features` and the features
// find nothing, and there is no odometry to fall back on).
std::optional<EgoMotionEstimate> EstimateMotion(const ScanFeatures& prev, const ScanFeatures& cur,
                                                const EstimatorOptions& options = {},
                                                const std::optional<Pose2>& odometry = {});

}  // namespace omninav::egomotion
