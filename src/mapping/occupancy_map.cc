#include "omninav/mapping/occupancy_map.h"

#include "omninav/mapping/height_tree.h"
#include "omninav/mapping/voxels.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "column_update.h"
#include "ray_casting.h"

namespace omninav::mapping {

OccupancyMap::OccupancyMap(const MappingOptions& options, const SensorConfig& sensors)
    : options_(options),
      sensors_(sensors),
      stereo_bayes_(options.stereo, options),
      lrf_bayes_(options.lrf, options),
      octree_(std::make_unique<HeightOcTree>(options.grid.resolution_m)),
      free_below_(Logit(options.octree_free_below)) {
  octree_->setProbHit(options.octree_prob_hit);
  octree_->setProbMiss(options.octree_prob_miss);
  octree_->setClampingThresMin(options.octree_clamp_min);
  octree_->setClampingThresMax(options.octree_clamp_max);
  clamp_min_ = octree_->getClampingThresMinLog();
  clamp_max_ = octree_->getClampingThresMaxLog();
  miss_saturates_ = octree_->getProbMissLog() <= 0.0f;
  hit_saturates_ = octree_->getProbHitLog() >= 0.0f;
  layout_ = std::make_unique<ColumnLayout>(*octree_, options.floor_margin_m, sensors.robot.height_m,
                                           sensors.lrf.mount.z);
}

OccupancyMap::~OccupancyMap() = default;

void OccupancyMap::Apply(const EventScratch& events, LayerCell CellLayers::*layer,
                         const BayesUpdater& bayes) {
  events.ForEach([&](const CellIndex& c, Event e, int level) {
    LayerCell& cell = layers_.Mutable(c).*layer;
    switch (e) {
      case kOccupiedEvent:
        bayes.Occupied(&cell, level);
        break;
      case kFreeEvent:
        bayes.Free(&cell, level);
        break;
      case kNoMeasurement:
        bayes.NoMeasurement(&cell);
        break;
      case kNoEvent:
        break;
    }
  });
}

void OccupancyMap::ApplyColumns(const ColumnUpdate& update) {
  for (const ColumnChange& c : update.columns) ApplyColumn(c);
  for (const octomap::OcTreeKey& key : update.other_hits) Track(key, UpdateVoxel(key, true));
}

void OccupancyMap::ApplyColumn(const ColumnChange& c) {
  CellColumn& cc = column_cells_.Mutable(c.cell);
  VoxelColumn column(octree_.get(), static_cast<octomap::key_type>(c.cell.x + kKeyCenter),
                     static_cast<octomap::key_type>(c.cell.y + kKeyCenter));
  // A voxel clamped at the bound an update pushes it to stays there (OctoMap's
  // updateNodeLogOdds clamps after adding): such updates are left out, exactly.
  const uint64_t misses = c.misses & ~c.hits & ~(miss_saturates_ ? cc.column_at_min : 0);
  const uint64_t hits = c.hits & ~(hit_saturates_ ? cc.column_at_max : 0);
  for (uint64_t levels = misses; levels != 0; levels &= levels - 1) {
    const int l = __builtin_ctzll(levels);
    Track(&cc, l, column.Update(layout_->KeyZ(l), false));
  }
  for (uint64_t levels = hits; levels != 0; levels &= levels - 1) {
    const int l = __builtin_ctzll(levels);
    Track(&cc, l, column.Update(layout_->KeyZ(l), true));
  }
  if (c.top_level >= 0) AddView(&cc, &column, c.top_level, c.across_plane());
}

const HeightNode* OccupancyMap::UpdateVoxel(const octomap::OcTreeKey& key, bool hit) {
  // A voxel the tree holds is updated in place - what updateNode does at the leaf with lazy
  // evaluation, without descending from the root a second time (the tree is never pruned:
  // every voxel is a leaf at full depth). A new one goes through updateNode.
  if (HeightNode* node = octree_->search(key)) {
    octree_->updateNodeLogOdds(node, hit ? octree_->getProbHitLog() : octree_->getProbMissLog());
    return node;
  }
  return octree_->updateNode(key, hit, /*lazy_eval=*/true);
}

void OccupancyMap::SetVoxel(double x, double y, double z, float log_odds) {
  octomap::OcTreeKey key;
  if (!octree_->coordToKeyChecked(x, y, z, key)) return;
  Track(key, octree_->setNodeValue(key, log_odds, /*lazy_eval=*/true));
}

void OccupancyMap::Track(const octomap::OcTreeKey& key, const HeightNode* node) {
  const int level = layout_->Level(key[2]);
  if (level >= 0) Track(&column_cells_.Mutable(KeyCell(key)), level, node);
}

void OccupancyMap::Track(CellColumn* cc, int level, const HeightNode* node) {
  if (node == nullptr) return;
  const uint64_t bit = uint64_t{1} << level;
  cc->column_present |= bit;
  const bool was = cc->column_held != 0;
  const float log_odds = node->getLogOdds();
  cc->column_occupied = log_odds > 0.0f ? cc->column_occupied | bit : cc->column_occupied & ~bit;
  cc->column_held = log_odds >= free_below_ ? cc->column_held | bit : cc->column_held & ~bit;
  cc->column_at_min = log_odds <= clamp_min_ ? cc->column_at_min | bit : cc->column_at_min & ~bit;
  cc->column_at_max = log_odds >= clamp_max_ ? cc->column_at_max | bit : cc->column_at_max & ~bit;
  if (was != (cc->column_held != 0)) {
    cc->height.Derive(cc->column_held != 0, layout_->LevelZ(0), layout_->resolution());
  }
}

void OccupancyMap::AddView(CellColumn* cc, VoxelColumn* column, int top_level, bool across_plane) {
  // The view counts at the column's highest voxel at or below its top that the tree holds
  // (occupied or not), else at the lowest above it.
  const uint64_t bit = top_level >= 63 ? ~uint64_t{0} : (uint64_t{2} << top_level) - 1;
  const uint64_t below = cc->column_present & bit, above = cc->column_present & ~bit;
  if (below == 0 && above == 0) return;  // the tree holds none of the column
  const int level = below ? 63 - __builtin_clzll(below) : __builtin_ctzll(above);
  HeightNode* node = column->Find(layout_->KeyZ(level));
  if (node == nullptr || node->views == UINT16_MAX) return;
  ++node->views;
  node->views_across_plane += across_plane;
  cc->height.Change(+1, level, 1, across_plane);
  cc->height.Derive(cc->column_held != 0, layout_->LevelZ(0), layout_->resolution());
}

OccupancyMap::Classes OccupancyMap::Classify(const CellIndex& c) const {
  return Classify(c, layers_.Get(c), stereo_bayes_, lrf_bayes_);
}

CellClass OccupancyMap::StereoClass(const CellIndex& c) const {
  return stereo_bayes_.Classify(layers_.Get(c).stereo);
}
CellClass OccupancyMap::LrfClass(const CellIndex& c) const {
  return lrf_bayes_.Classify(layers_.Get(c).lrf);
}
double OccupancyMap::StereoProbability(const CellIndex& c) const {
  return stereo_bayes_.Probability(layers_.Get(c).stereo);
}
double OccupancyMap::LrfProbability(const CellIndex& c) const {
  return lrf_bayes_.Probability(layers_.Get(c).lrf);
}

bool OccupancyMap::Free(const CellIndex& c) const { return Classify(c).free; }

bool OccupancyMap::LrfObstacleNear(const CellIndex& c) const {
  if (options_.fusion_surface_radius_m <= 0.0) return true;
  const double res = options_.grid.resolution_m;
  const int r = static_cast<int>(std::floor(options_.fusion_surface_radius_m / res + 1e-9));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy > r * r) continue;
      const CellIndex n{c.x + dx, c.y + dy};
      if (lrf_bayes_.Classify(layers_.Get(n).lrf) == CellClass::kObstacle) return true;
    }
  }
  return false;
}

bool OccupancyMap::Observed(const CellIndex& c) const {
  const CellLayers& l = layers_.Get(c);
  return l.stereo.touched || l.lrf.touched;
}

CellBox OccupancyMap::ExploredBounds() const {
  const CellBox a = layers_.Bounds(), b = column_cells_.Bounds();
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {{std::min(a.min.x, b.min.x), std::min(a.min.y, b.min.y)},
          {std::max(a.max.x, b.max.x), std::max(a.max.y, b.max.y)}};
}

CellBox OccupancyMap::Window(const Pose2& world_T_robot) const {
  return WindowAround(world_T_robot.translation(), options_.grid.window_cells,
                      options_.grid.resolution_m);
}

void OccupancyMap::ForgetOutside(const CellBox& keep) {
  layers_.EraseTilesOutside(keep);
  column_cells_.EraseTilesOutside(keep);
  // Rebuild the tree from the voxels inside the kept block, with their views (deleting
  // nodes one by one from a lazily updated tree is not supported by OctoMap).
  const double res = options_.grid.resolution_m;
  auto kept = std::make_unique<HeightOcTree>(res);
  CopySensorModel(*octree_, kept.get());
  const octomap::point3d min(static_cast<float>(keep.min.x * res),
                             static_cast<float>(keep.min.y * res), -1000.0f);
  const octomap::point3d max(static_cast<float>((keep.max.x + 1) * res),
                             static_cast<float>((keep.max.y + 1) * res), 1000.0f);
  for (auto it = octree_->begin_leafs_bbx(min, max), end = octree_->end_leafs_bbx(); it != end;
       ++it) {
    HeightNode* node = kept->setNodeValue(it.getKey(), it->getLogOdds(), /*lazy_eval=*/true);
    node->views = it->views;
    node->views_across_plane = it->views_across_plane;
  }
  kept->updateInnerOccupancy();
  octree_ = std::move(kept);
}

void OccupancyMap::Finish() { octree_->updateInnerOccupancy(); }

}  // namespace omninav::mapping
