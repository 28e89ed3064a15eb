#pragma once

#include <memory>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/mapping/grid_index.h"
#include "omninav/mapping/occupancy.h"
#include "omninav/mapping/tiled_grid.h"

namespace octomap {
class OcTree;
}

namespace omninav::mapping {

// What the updates did, for reports and tests.
struct MapCounters {
  long stereo_frames = 0;
  long stereo_frames_blank = 0;  // left out: fewer matches than MappingOptions::stereo_blank_share
  long lrf_scans = 0;
  long stereo_points = 0;
  long obstacle_voxels_inserted = 0;  // per frame, after deduplication, summed
  long stereo_rays_skipped = 0;       // free updates left out by the visibility check (ray)
  long stereo_cells_skipped = 0;      // cells left out by the visibility check (cell, ray)
  long stereo_ranges_from_lrf = 0;    // stereo detections placed at the LRF's range
};

// The map of Secs. II and III: one probabilistic occupancy layer per sensor on a
// world-aligned grid, obstacle geometry in an OctoMap OcTree whose columns back a per-cell
// height mean and variance, the visibility check of eq. (3), and the classification and
// fusion into a free-space map.
//
// Each Insert*() is one observation: every cell receives at most one event from it (O wins
// over not-O, not-O over "no measurement").
class MapBuilder {
 public:
  MapBuilder(const MappingOptions& options, const SensorConfig& sensors);
  ~MapBuilder();
  MapBuilder(const MapBuilder&) = delete;
  MapBuilder& operator=(const MapBuilder&) = delete;

  // One disparity image taken at robot pose world_T_robot.
  void InsertStereo(const DisparityImage& image, const Pose2& world_T_robot);
  // One LRF scan taken at robot pose world_T_robot.
  void InsertScan(const LaserRecord& scan, const Pose2& world_T_robot);

  CellClass StereoClass(const CellIndex& c) const;
  CellClass LrfClass(const CellIndex& c) const;
  double StereoProbability(const CellIndex& c) const;
  double LrfProbability(const CellIndex& c) const;
  // The fused free-space map (Sec. II-B.2).
  bool Free(const CellIndex& c) const;
  // Whether either layer has seen the cell (an O or not-O event; directions without a
  // measurement only count, and do not make a cell known).
  bool Observed(const CellIndex& c) const;
  const MapCell& cell(const CellIndex& c) const { return grid_.Get(c); }

  // Fused free-space classes of a block, row-major from block.min, bottom row first:
  // 254 free, 0 occupied, 205 never seen (map_server values).
  void FreeSpaceBlock(const CellBox& block, std::vector<uint8_t>* out) const;

  // The robot-centred navigation window (window_cells x window_cells) at a pose.
  CellBox Window(const Pose2& world_T_robot) const;
  // The block of every cell ever written.
  CellBox ExploredBounds() const { return grid_.Bounds(); }
  // Frees what lies outside `keep` (window mode: memory stays flat over long runs).
  void ForgetOutside(const CellBox& keep);

  // Obstacle geometry. Call Finish() before writing it out: it brings the tree's inner
  // nodes up to date (updates are lazy for speed).
  const octomap::OcTree& octree() const { return *octree_; }
  void Finish();

  bool stereo_present() const { return sensors_.has_stereo; }
  const MappingOptions& options() const { return options_; }
  const SensorConfig& sensors() const { return sensors_; }
  const MapCounters& counters() const { return counters_; }
  size_t MemoryBytes() const { return grid_.MemoryBytes(); }

 private:
  struct Impl;
  bool FreeOf(const MapCell& cell) const;

  MappingOptions options_;
  SensorConfig sensors_;
  BayesUpdater stereo_bayes_;
  BayesUpdater lrf_bayes_;
  TiledGrid<MapCell> grid_;
  std::unique_ptr<octomap::OcTree> octree_;
  std::unique_ptr<Impl> impl_;
  MapCounters counters_;
};

}  // namespace omninav::mapping
