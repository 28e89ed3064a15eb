#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "omninav/core/pose2.h"
#include "omninav/egomotion/correlative.h"
#include "omninav/egomotion/icp.h"

namespace omninav::egomotion {

struct ScanFeatures;

// Scan-to-map matching (beyond the paper; Cartographer and Karto match each scan against a
// submap or a chain of recent scans): a scan-to-scan estimate's small errors add up, half a
// degree of heading puts a wall a cell off 6 m away. The local map keeps key scans at their
// estimated poses, spread over the area the robot is in, and each new scan is refined
// against all of them: while the robot stays in a known area (looking round, driving back
// and forth) its pose error stays bounded by the map's.
struct LocalMapOptions {
  bool enabled = true;  // false: scan to scan alone, as the paper
  int max_scans = 30;   // key scans kept; beyond, the one farthest from the robot goes
  // A scan becomes a key when no key is within both of these of its pose.
  double key_distance_m = 0.3;
  double key_angle_rad = 10.0 * M_PI / 180.0;
  // A refinement that moves the scan-to-scan prediction farther than this is refused.
  double max_correction_m = 0.3;
  double max_correction_rad = 5.0 * M_PI / 180.0;
  // A prediction aligning worse than this with the map (mean likelihood) is searched for
  // round it first (a lost scan, a bad pair) within the window below.
  double search_below_score = 0.5;
  double search_window_m = 0.5;
  double search_window_rad = 15.0 * M_PI / 180.0;
  // The refinement is kept only if it aligns no worse than the prediction by this much.
  double max_score_drop = 0.02;
  // The tracker first matches the scan against the map from the motion predicted by
  // odometry (when fused) or the last motion, as Cartographer's local matching does; a
  // match that aligns at least this well (mean likelihood) and fixes every direction is
  // the estimate, and the scan-to-scan estimator runs only otherwise (> 1: always).
  double match_first_score = 0.75;
};

// The outcome of matching a scan against the local map.
struct MapMatch {
  Pose2 world_T_lrf;             // the matched pose (the prediction when not accepted)
  bool accepted = false;         // false: the prediction stands
  bool searched = false;         // the correlative search ran first
  bool degenerate = false;       // the map leaves a direction free: it kept the prediction's value
  double predicted_score = 0.0;  // mean likelihood against the map, of the prediction
  double score = 0.0;            // ... and of the matched pose
};

class LocalScanMap {
 public:
  LocalScanMap(const LocalMapOptions& options, const CorrelativeOptions& grid,
               const PointToLineOptions& refine, double degenerate_ratio);
  ~LocalScanMap();

  bool empty() const { return keys_.empty(); }
  size_t key_scans() const { return keys_.size(); }
  // Bytes held by the key scans, the likelihood field and the refinement target.
  size_t memory_bytes() const;

  // The scan refined against the map from `predicted` (world_T_lrf); `scan.points` in the
  // LRF frame.
  MapMatch Match(const ScanFeatures& scan, const Pose2& predicted) const;
  // The scan joins the map at `world_T_lrf` when it is a key scan; true when it did.
  bool Insert(const ScanFeatures& scan, const Pose2& world_T_lrf);

 private:
  struct Key {
    Pose2 world_T_lrf;
    Points2 points_world;
    std::vector<double> ranges_m;
  };
  void Rebuild();
  // Mean likelihood exp(-d^2 / 2 sigma^2) of the points at `world_T_lrf`, d to the nearest
  // map point (0 beyond the refinement's correspondence distance).
  double Score(const Points2& sparse, const Pose2& world_T_lrf) const;
  // The likelihood field of the keys' points, for the correlative search (built on demand).
  const LikelihoodGrid& Grid() const;

  LocalMapOptions options_;
  CorrelativeOptions grid_options_;
  PointToLineOptions refine_;
  double degenerate_ratio_;
  double max_range_m_;  // a key keeps its points within this of its LRF
  std::deque<Key> keys_;
  mutable std::unique_ptr<LikelihoodGrid> grid_;  // over the keys' points, world frame
  std::unique_ptr<LineTarget> target_;
};

}  // namespace omninav::egomotion
