#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "omninav/core/options.h"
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
// LocalMapOptions: core/options.h (configuration egomotion.local_map).

// The outcome of matching a scan against the local map.
struct MapMatch {
  Pose2 world_T_lrf;             // the matched pose (the prediction when not accepted)
  bool accepted = false;         // false: the prediction stands
  bool searched = false;         // the correlative search ran first
  bool degenerate = false;       // the map leaves a direction free: it kept the prediction's value
  double conditioning = 0.0;     // smaller / larger eigenvalue of the refinement's J^T J (xy)
  double predicted_score = 0.0;  // mean likelihood against the map, of the prediction
  double score = 0.0;            // ... and of the matched pose
  // The refinement's J^T J over (x, y, theta) of world_T_lrf when accepted, the direction a
  // degenerate match leaves free taken out (zero otherwise); over the range noise's variance
  // it is the match's information.
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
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
    Points2 points_world;  // its returns within key_range_m, and their normals (world frame),
    std::vector<Eigen::Vector2d> normals_world;  // computed once, from the key's own scan order
    std::vector<char> has_normal;
    std::vector<uint8_t> direction_bin;  // of the normal, in eight bins of 45 degrees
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
