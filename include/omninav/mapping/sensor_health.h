#pragma once

#include <utility>
#include <vector>

#include "omninav/core/trajectory.h"

namespace omninav::mapping {

// What a sensor stream's time stamps say about it: its period, missing records (gaps) and
// the jitter of its stamps.
struct StreamTiming {
  long records = 0;
  double median_period_s = 0.0;
  long gaps = 0;             // intervals longer than 1.5 periods
  long missing_records = 0;  // estimated from the gaps: round(gap / period) - 1 each
  double longest_gap_s = 0.0;
  // 1-sigma jitter of single stamps, robustly from the intervals (1.4826 MAD / sqrt 2: each
  // interval carries two stamps' errors; gaps do not sway it).
  double stamp_jitter_s = 0.0;
};

// `times` in the order read (non-decreasing).
StreamTiming AnalyzeStream(const std::vector<double>& times);

struct OdometryCheckOptions {
  double window_s = 1.0;  // motions are compared over stretches this long
  // A stretch disagrees when odometry's motion and the reference's differ by more than this
  // in translation (plus the share of the stretch's length) or in heading (plus the share
  // of the turn).
  double translation_m = 0.10;
  double translation_share = 0.10;
  double heading_rad = 0.052;  // 3 degrees
  double heading_share = 0.10;
  double merge_s = 1.0;  // disagreeing stretches closer than this form one interval
};

// Odometry step by step against a reference (ego-motion, truth): where wheels slipped or
// stuck.
struct OdometryCheck {
  long steps = 0;  // stretches compared
  long disagreeing = 0;
  std::vector<std::pair<double, double>> intervals;  // [start, end] of disagreeing stretches
  double max_heading_error_rad = 0.0;
};

// Compares, over stretches of `times` about options.window_s long, the motion of `odometry` with
// that of `reference` (both interpolated; times outside either are skipped).
OdometryCheck CheckOdometry(const Trajectory& odometry, const Trajectory& reference,
                            const std::vector<double>& times,
                            const OdometryCheckOptions& options = {});

}  // namespace omninav::mapping
