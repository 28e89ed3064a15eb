#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/egomotion/evaluation.h"
#include "omninav/egomotion/pose_graph.h"
#include "omninav/mapping/log_mapper.h"

namespace omninav::pipeline {

struct BuildProgress {
  double fraction = 0.0;  // of the log's time span mapped so far
  long frames = 0;        // observations mapped (LRF scans and stereo frames)
  double frames_per_s = 0.0;
  double eta_s = 0.0;
};

struct BuildOptions {
  std::string config_path;   // configuration YAML; empty: the defaults
  std::string sensors_path;  // a bag's sensors.yaml; empty: the one beside it
  // slam: the online ego-motion optimised over a pose graph with loop closures (default).
  mapping::PoseSource pose = mapping::PoseSource::kSlam;
  std::optional<VisibilityMode> visibility;  // overrides the configuration's
  double from_s = -1e300;
  double to_s = 1e300;
  bool window = false;       // export the final robot-centred window only
  bool force = false;        // replace OUT
  bool save_clouds = false;  // each stereo frame's world-frame cloud under OUT/clouds/
  bool skip_bad = false;
  std::function<void(const BuildProgress&)> progress;  // about twice a second
  std::function<bool()> stop;                          // true: stop, write what was built
};

// What the command prints at the end; the whole report is OUT/report.json.
struct BuildSummary {
  std::string out_dir;
  bool partial = false;  // stopped before the end of the log
  bool lrf_only = false;
  long lrf_scans = 0, stereo_frames = 0, skipped_records = 0;
  double log_duration_s = 0.0, wall_s = 0.0;
  double median_frame_ms = 0.0, p95_frame_ms = 0.0;       // map update + ego-motion per observation
  std::optional<double> false_free_share, free_coverage;  // when the log has a truth map
  // ... and, when it has its world file, the objects with free cells, most first (up to 5
  // described, "box (3.40, 2.60) z 0.42-0.46, world line 41: 2 of 64 cells free").
  std::optional<int> objects_freed, objects;
  std::vector<std::string> objects_freed_worst;
  std::optional<double> egomotion_success, end_error_m, travelled_m;  // when it has truth
  std::optional<double> ate_m;                      // ATE after the best rigid alignment
  std::optional<std::pair<double, double>> rpe_1m;  // RPE over 1 m: metres, radians
  // Consecutive scans put together by the pose source and by the reference (evaluation.h).
  std::optional<egomotion::PairAlignment> alignment;
  // ... and scans 1 m apart (the RPE's windows; CompareWindowAlignment).
  std::optional<egomotion::PairAlignment> window_alignment;
  // slam: the online trajectory's figures beside, and the pose graph.
  std::optional<double> online_success, online_ate_m;
  std::optional<std::pair<double, double>> online_rpe_1m;
  std::optional<egomotion::PoseGraphSummary> graph;
  long movers = 0;  // moving obstacles tracked (mapping::MoverTracker), kept out of the maps
  double mover_longest_m = 0.0;
  std::vector<std::string> clock_notes;   // streams whose stamps were held, repaired or rebuilt
  std::vector<std::string> health_notes;  // sensor faults seen: gaps, blackouts, odometry, jitter
};

// `omninav build`: maps a log v1 or a Carmen log with the chosen pose source into OUT
// (written in a staging directory and renamed into place: OUT appears whole or not at all):
// map.bt, obstacles.pcd, freespace/stereo/lrf .pgm/.yaml, height_mean.png/.yaml, panel.png,
// trajectory.png, trajectory.tum, odometry.tum, reference.tum (with truth) and report.json
// (docs/formats.md). Throws InputError / IoError with the file and line; a stop request
// still writes everything, marked partial.
BuildSummary BuildMaps(const std::string& log, const std::string& out, const BuildOptions& options);

std::string FormatBuildSummary(const BuildSummary& summary);

}  // namespace omninav::pipeline
