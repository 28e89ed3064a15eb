#pragma once

#include <functional>
#include <vector>

#include "omninav/core/trajectory.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/egomotion/pose_graph.h"
#include "omninav/io/record_source.h"

namespace omninav::egomotion {

struct LogTrackOptions {
  EstimatorOptions estimator;
  // Also build and optimise the pose graph (the offline trajectory, `build --pose slam`).
  bool optimise = true;
  PoseGraphOptions graph;
  double from_s = -1e300;  // scans outside [from_s, to_s] are not tracked
  double to_s = 1e300;
  std::function<void(double)> progress;  // with each scan's time; may throw Interrupted
  std::function<bool()> stop;            // true: stop reading (the result says `stopped`)
  // Keep each scan's points (LRF frame) when the log has TRUTH records, for
  // ComparePairAlignment (evaluation.h).
  bool keep_scans = false;
};

struct LogTrackResult {
  Trajectory online;     // the robot in the world at each scan: EgoMotionTracker
  Trajectory optimised;  // ... after the pose graph (empty unless options.optimise)
  Trajectory odometry;   // the log's ODOM records
  Trajectory truth;      // its TRUTH records (a Carmen log's corrected poses)
  long scans = 0;
  long pairs = 0, failed = 0, degenerate = 0, disagreements = 0, map_matched = 0;
  std::vector<double> ms;  // per scan: the tracker (features, estimate, local map)
  // With keep_scans and TRUTH records: each tracked scan's points and time stamp.
  std::vector<Points2> scan_points;
  std::vector<double> scan_times;
  PoseGraphSummary graph;
  bool stopped = false;
};

// Tracks every LRF scan of a log (the first pass of `omninav build`): the tracker starts at
// the first TRUTH pose read before the first scan (else the origin); each scan gets the
// odometry pose interpolated at its time stamp (the scan waits for the next ODOM record,
// at most 1 s of log; at the end, or without odometry after it, the latest one). With
// `optimise`, every scan joins the pose graph, which is optimised at the end. Throws what
// the source throws.
LogTrackResult TrackLog(io::RecordSource& source, const LogTrackOptions& options);

}  // namespace omninav::egomotion
