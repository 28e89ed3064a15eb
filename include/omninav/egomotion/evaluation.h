#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>

#include "omninav/core/trajectory.h"
#include "omninav/core/trajectory_metrics.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/io/record_source.h"

namespace omninav::egomotion {

// The success criterion of every ego-motion figure: an estimate's error against the
// reference motion (Between(reference, estimate)) within 10 cm and 2 degrees.
inline bool WithinSuccess(const Pose2& error) {
  return error.translation().norm() <= 0.10 && std::fabs(error.theta) <= 2.0 * M_PI / 180.0;
}

// Whole-trajectory figures of one trajectory against the reference, over the poses at the
// scans that have both (definitions in core/trajectory_metrics.h): ATE after the best rigid
// alignment, RPE over 1 m and 10 m of reference path. Empty when there is no reference (or
// the reference path is shorter than the distance).
struct TrajectoryFigures {
  std::optional<AbsoluteTrajectoryError> ate;
  std::optional<RelativePoseError> rpe_1m, rpe_10m;
};

struct EvaluationSummary {
  long pairs = 0;
  long with_reference = 0;
  long success = 0;  // within 10 cm and 2 degrees of the reference motion
  // Misses where the reference motion aligns the two scans better (mean likelihood) than the
  // estimate: the estimate is in a wrong basin. The other misses sit at an alignment optimum
  // the reference does not reach - the scans alone cannot tell which of the two is off.
  long misses_reference_aligns_better = 0;
  double median_translation_error_m = 0.0;
  double median_rotation_error_rad = 0.0;
  double median_ms = 0.0;
  double p95_ms = 0.0;
  long degenerate = 0;
  long disagreements = 0;
  long odometry_rejected = 0;  // --odom fuse: pairs whose odometry failed the gate
  // Baselines on the same pairs: PCL ICP alone from identity (0.5 m correspondences) and
  // from odometry (0.2 m), and odometry alone (success counts; odometry ones need odometry).
  long icp_identity_success = 0;
  long icp_odometry_success = 0;
  long odometry_success = 0;
  long with_odometry = 0;
  double travelled_m = 0.0;    // along the reference
  double final_error_m = 0.0;  // accumulated estimate vs reference, at the end
  bool baselines = false;      // the PCL ICP baselines were run
  // Trajectories against the reference: the accumulated estimate; PCL ICP from odometry (0.2 m)
  // accumulated pair by pair as the estimate is (from identity, 0.5 m, on a pair without
  // odometry; baselines only); odometry alone (printed with the baselines).
  TrajectoryFigures estimate_figures, icp_odometry_figures, odometry_figures;
  double success_share() const { return with_reference ? double(success) / with_reference : 0.0; }
};

// Runs the estimator over every consecutive scan pair of a log and writes, into the existing
// directory `out_dir`: pairs.csv (one row per pair: times, estimate, reference, errors,
// source, inliers, degeneracy, disagreement, ms), trajectory.tum, odometry.tum and, when the
// log has reference poses, reference.tum (TUM: t x y z qx qy qz qw). `progress` is called
// with each scan's time (may throw Interrupted).
// The trajectories at the scans, for a plot: the accumulated estimate (from the first
// reference pose, or the origin), odometry moved to the same start, and the reference.
struct EvaluationTrajectories {
  Trajectory estimate, odometry, reference;
};

// `baselines`: also run the PCL ICP baselines (about doubles the time).
EvaluationSummary EvaluateLog(io::RecordSource& source, const EstimatorOptions& options,
                              const std::string& out_dir,
                              const std::function<void(double)>& progress = {},
                              bool baselines = true,
                              EvaluationTrajectories* trajectories = nullptr);

std::string FormatSummary(const EvaluationSummary& s);

// How well two trajectories align each consecutive pair of scans, without trusting either:
// per pair, the median distance of the later scan's points to the nearest point of the
// earlier one (within max_distance_m; a pair with fewer than 10 such points is left out)
// with each trajectory's relative pose. A reference that is itself the output of a SLAM
// system (a Carmen log's corrected poses) has errors of its own: where the estimate misses
// it (egomotion::WithinSuccess), this tells which of the two puts the scans together better.
struct PairAlignment {
  long pairs = 0;
  double median_estimate_m = 0.0;    // the median over pairs of the estimate's residual
  double median_reference_m = 0.0;   // ... and the reference's
  long misses = 0;                   // pairs whose estimate misses the reference motion
  long misses_estimate_tighter = 0;  // ... where the estimate's residual is the smaller
};
// `*scans[i]` in the LRF frame at `estimate[i]` and `reference[i]` (world_T_lrf each); the
// scans by pointer, so that a caller's kept scans are not copied.
PairAlignment ComparePairAlignment(const std::vector<const Points2*>& scans,
                                   const std::vector<Pose2>& estimate,
                                   const std::vector<Pose2>& reference,
                                   double max_distance_m = 0.5);
// The same over the relative pose error's pairs (RpePairs: each scan and the first one
// `window_m` of the reference's travel later): which of the two puts scans a metre apart
// together better where their turns differ by more than `off_rad` (a miss). The estimate's
// motion over a window is the sum of many matches, none of them between those two scans.
PairAlignment CompareWindowAlignment(const std::vector<const Points2*>& scans,
                                     const std::vector<Pose2>& estimate,
                                     const std::vector<Pose2>& reference, double window_m,
                                     double off_rad, double max_distance_m = 0.5);

}  // namespace omninav::egomotion
