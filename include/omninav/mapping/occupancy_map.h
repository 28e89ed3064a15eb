#pragma once

#include <cstdint>  // before OcTreeKey.h, which uses uint16_t without it
#include <memory>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/core/sensor_config.h"
#include "omninav/mapping/column_layout.h"
#include "omninav/mapping/grid_index.h"
#include "omninav/mapping/occupancy.h"
#include "omninav/mapping/tiled_grid.h"

namespace omninav::mapping {

class EventScratch;
class HeightNode;
class HeightOcTree;
class VoxelColumn;
struct ColumnChange;
struct ColumnUpdate;

// The map of Secs. II and III, passive (Cartographer's ProbabilityGrid to its inserters):
// one probabilistic occupancy layer per sensor on a world-aligned grid, the OctoMap tree
// that is the one store of obstacle geometry and of the views behind each cell's height
// statistics (Sec. III; the statistics are derived from the tree's column and kept in step
// with it), and the classification and fusion into a free-space map. The inserters
// (StereoInserter, LrfInserter) compute what an observation says; the map applies it.
class OccupancyMap {
 public:
  OccupancyMap(const MappingOptions& options, const SensorConfig& sensors);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  CellClass StereoClass(const CellIndex& c) const;
  CellClass LrfClass(const CellIndex& c) const;
  double StereoProbability(const CellIndex& c) const;
  double LrfProbability(const CellIndex& c) const;
  // The fused free-space map (Sec. II-B.2).
  bool Free(const CellIndex& c) const;
  // Both layers' classes of a cell and the fused verdict, classified once (for a reader
  // that needs more than Free(), as the planner's window).
  struct Classes {
    CellClass stereo;  // as the layer says, before fusion_height_check
    CellClass lrf;
    bool free;
    bool observed;  // as Observed()
  };
  Classes Classify(const CellIndex& c) const;
  // Calls f(cell, classes) for every observed cell of `block` (in no particular order: a
  // tile at a time); the others are unknown to every reader, and left out unclassified.
  template <typename F>
  void ForEachObserved(const CellBox& block, F&& f) const {
    // The classifiers copied into locals: f may write bytes (an image), which the compiler
    // must assume alias the map's members, and would read them again for every cell.
    const BayesUpdater stereo = stereo_bayes_, lrf = lrf_bayes_;
    layers_.ForEachIn(block, [&](const CellIndex& c, const CellLayers& l) {
      if (l.stereo.touched || l.lrf.touched) f(c, Classify(c, l, stereo, lrf));
    });
  }
  // Whether either layer has seen the cell (an O or not-O event; directions without a
  // measurement only count, and do not make a cell known).
  bool Observed(const CellIndex& c) const;
  MapCell cell(const CellIndex& c) const { return MapCell{layers_.Get(c), column_cell(c)}; }
  // The cell's two layers, and its column (cheaper than cell() for a reader of one part).
  const CellLayers& layers(const CellIndex& c) const { return layers_.Get(c); }
  const CellColumn& column_cell(const CellIndex& c) const { return column_cells_.Get(c); }
  // The cell's obstacle height statistics (Sec. III), from its tree column.
  const HeightStats& heights(const CellIndex& c) const { return column_cells_.Get(c).height; }

  // The robot-centred navigation window (window_cells x window_cells) at a pose.
  CellBox Window(const Pose2& world_T_robot) const;
  // The block of every cell ever written.
  CellBox ExploredBounds() const;
  // Frees what lies outside `keep` (window mode: memory stays flat over long runs).
  void ForgetOutside(const CellBox& keep);

  // Obstacle geometry. Call Finish() before writing it out: it brings the tree's inner
  // nodes up to date (updates are lazy for speed; the tree is never pruned, so that every
  // voxel keeps its own views).
  const HeightOcTree& octree() const { return *octree_; }
  const ColumnLayout& columns() const { return *layout_; }
  void Finish();

  // Updates, from the inserters. One observation's staged events by Bayes' rule, eqs. (1)
  // and (2), into one layer.
  void ApplyStereo(const EventScratch& events) {
    Apply(events, &CellLayers::stereo, stereo_bayes_);
  }
  void ApplyLrf(const EventScratch& events) { Apply(events, &CellLayers::lrf, lrf_bayes_); }
  // One frame's voxel hits and misses into the tree (misses first, as OctoMap's
  // insertPointCloud; a key in both is a hit), then its view of each column it saw, counted
  // at the column's highest voxel in the tree at or below the frame's top (else the lowest
  // above it).
  void ApplyColumns(const ColumnUpdate& update);
  // Sets one voxel's log-odds (for tools and tests that edit the tree); the cell's height
  // statistics follow (a column left without a voxel at or above octree_free_below has none).
  void SetVoxel(double x, double y, double z, float log_odds);

  const BayesUpdater& stereo_bayes() const { return stereo_bayes_; }
  const BayesUpdater& lrf_bayes() const { return lrf_bayes_; }
  bool stereo_present() const { return sensors_.has_stereo; }
  const MappingOptions& options() const { return options_; }
  const SensorConfig& sensors() const { return sensors_; }
  size_t MemoryBytes() const { return layers_.MemoryBytes() + column_cells_.MemoryBytes(); }

 private:
  void Apply(const EventScratch& events, LayerCell CellLayers::*layer, const BayesUpdater& bayes);
  // Whether the LRF layer has an obstacle within fusion_surface_radius_m of c.
  bool LrfObstacleNear(const CellIndex& c) const;
  // Classify() of a cell's layers already looked up, by the layers' classifiers (inline:
  // every cell of every window).
  Classes Classify(const CellIndex& c, const CellLayers& l, const BayesUpdater& stereo_bayes,
                   const BayesUpdater& lrf_bayes) const;
  // Keeps the cell's column masks and height statistics true to the tree after a voxel's
  // update: the statistics hold while one voxel of the column is at or above
  // octree_free_below.
  void Track(const octomap::OcTreeKey& key, const HeightNode* node);
  void Track(CellColumn* cc, int level, const HeightNode* node);
  // One voxel's hit or miss (lazy, as OctoMap's updateNode).
  const HeightNode* UpdateVoxel(const octomap::OcTreeKey& key, bool hit);
  // One column's share of ApplyColumns.
  void ApplyColumn(const ColumnChange& c);
  // Counts one view of a column in the tree and in the cell's statistics.
  void AddView(CellColumn* cc, VoxelColumn* column, int top_level, bool across_plane);

  MappingOptions options_;
  SensorConfig sensors_;
  BayesUpdater stereo_bayes_;
  BayesUpdater lrf_bayes_;
  TiledGrid<CellLayers> layers_;
  TiledGrid<CellColumn> column_cells_;
  std::unique_ptr<HeightOcTree> octree_;
  std::unique_ptr<ColumnLayout> layout_;
  float free_below_;                           // log-odds under which a voxel is observed free
  float clamp_min_ = 0.0f, clamp_max_ = 0.0f;  // the tree's clamping bounds (log-odds)
  bool miss_saturates_ = true, hit_saturates_ = true;  // a miss lowers, a hit raises
};

inline OccupancyMap::Classes OccupancyMap::Classify(const CellIndex& c, const CellLayers& l,
                                                    const BayesUpdater& stereo_bayes,
                                                    const BayesUpdater& lrf_bayes) const {
  const CellClass stereo = stereo_bayes.Classify(l.stereo);
  const CellClass lrf = lrf_bayes.Classify(l.lrf);
  // Beyond the paper (option fusion_height_check): where the LRF sees free space, a stereo
  // obstacle with material across the LRF's scan plane in most of the stereo's views of the
  // cell is one the LRF would see: it is the blur of the stereo's range intervals. Table tops and
  // seats above thin legs, and low boxes, which the LRF cannot see, are not affected. Blur lies
  // near the surface it blurs, which the LRF sees: a stereo obstacle far from every LRF
  // obstacle is one the LRF cannot see (glass) and stays.
  auto blurred = [&] {
    const HeightStats& h = heights(c);
    return 2 * h.at_plane_n > h.n && h.at_plane_n >= options_.fusion_min_views;
  };
  const bool blur = options_.fusion_height_check && stereo == CellClass::kObstacle &&
                    lrf == CellClass::kFree && blurred() && LrfObstacleNear(c);
  const CellClass fused_stereo = blur ? CellClass::kUndecidedWithObservation : stereo;
  return {stereo, lrf, FusedFree(fused_stereo, lrf, sensors_.has_stereo),
          l.stereo.touched || l.lrf.touched};
}

}  // namespace omninav::mapping
