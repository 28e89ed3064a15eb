#include "omninav/mapping/map_builder.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "omninav/mapping/grid_ray.h"
#include "omninav/mapping/stereo_columns.h"
#include "omninav/stereo/disparity_cloud.h"

namespace omninav::mapping {
namespace {

// Per-observation events; a cell keeps the strongest one it is given.
enum Event : uint8_t { kNoEvent = 0, kNoMeasurement = 1, kFreeEvent = 2, kOccupiedEvent = 3 };

// Dense staging of one observation's events in a square around the sensor, so that each
// cell is updated once per observation however many rays cross it. Only the touched cells
// are cleared between observations.
class EventScratch {
 public:
  void Reset(const CellIndex& center, int radius) {
    for (int idx : touched_) cells_[idx] = kNoEvent;
    touched_.clear();
    side_ = 2 * radius + 1;
    if (cells_.size() != static_cast<size_t>(side_) * side_) {
      cells_.assign(static_cast<size_t>(side_) * side_, kNoEvent);
    }
    origin_ = {center.x - radius, center.y - radius};
  }

  void Mark(const CellIndex& c, Event e) {
    const int x = c.x - origin_.x;
    const int y = c.y - origin_.y;
    if (x < 0 || y < 0 || x >= side_ || y >= side_) return;
    const int idx = y * side_ + x;
    if (cells_[idx] == kNoEvent) touched_.push_back(idx);
    cells_[idx] = std::max<uint8_t>(cells_[idx], e);
  }

  template <typename F>
  void ForEach(F&& f) const {
    for (int idx : touched_) {
      f(CellIndex{origin_.x + idx % side_, origin_.y + idx / side_},
        static_cast<Event>(cells_[idx]));
    }
  }

 private:
  std::vector<uint8_t> cells_;
  std::vector<int> touched_;
  CellIndex origin_;
  int side_ = 0;
};

// Calls f(cell, t_mid) for the cells of the wedge of angular `width` around `bearing`, out
// to `max_range`: one central ray from the origin, and more rays beyond the distance where
// the wedge grows wider than a cell, so that far cells between two directions are not
// missed. Cells may be visited more than once.
template <typename F>
void ForEachWedgeCell(const Eigen::Vector2d& origin, double bearing, double width, double max_range,
                      double resolution, F&& f) {
  const int n = std::clamp(static_cast<int>(std::ceil(width * max_range / resolution)), 1, 16);
  const double t_split = width > 0.0 ? resolution / width : max_range;
  for (int j = 0; j < n; ++j) {
    const bool central = j == n / 2;
    const double a = n == 1 ? bearing : bearing + width * ((j + 0.5) / n - 0.5);
    const double t_start = central ? 0.0 : t_split;
    if (t_start >= max_range) continue;
    for (GridRayIterator it(origin, {std::cos(a), std::sin(a)}, max_range, resolution); !it.done();
         it.Next()) {
      if (it.t_exit() <= t_start) continue;
      f(it.cell(), it.t_mid());
    }
  }
}

uint64_t CellKey(const CellIndex& c) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(c.x)) << 32) | static_cast<uint32_t>(c.y);
}

}  // namespace

struct MapBuilder::Impl {
  explicit Impl(const StereoConfig& config) : model(config) {}
  stereo::OmniStereoModel model;
  ColumnOptions column_options;
  stereo::StereoPoints points;
  pcl::PointCloud<pcl::PointXYZ> world_cloud;
  std::vector<StereoColumn> columns;
  EventScratch scratch;
  std::vector<std::pair<CellIndex, double>> ray_cells;
  octomap::KeySet keys;
  std::unordered_map<uint64_t, float> column_top;
  int scratch_radius = 0;
};

MapBuilder::MapBuilder(const MappingOptions& options, const SensorConfig& sensors)
    : options_(options),
      sensors_(sensors),
      stereo_bayes_(options.stereo, options),
      lrf_bayes_(options.lrf, options),
      octree_(std::make_unique<octomap::OcTree>(options.grid.resolution_m)),
      impl_(std::make_unique<Impl>(sensors.stereo)) {
  ColumnOptions& co = impl_->column_options;
  co.floor_margin_m = options.floor_margin_m;
  co.robot_height_m = sensors.robot.height_m;
  co.range_k = options.stereo_range_k;
  co.floor_k = options.floor_sigma_k;
  co.max_range_m = options.stereo_max_range_m;
  co.min_support = options.stereo_min_support;
  co.interval_pixels_max = options.stereo_interval_pixels;
  const double reach =
      std::max({options.stereo_max_range_m, options.lrf_max_range_m, options.no_return_range_m}) +
      1.0;
  impl_->scratch_radius = static_cast<int>(std::ceil(reach / options.grid.resolution_m));
}

MapBuilder::~MapBuilder() = default;

void MapBuilder::InsertStereo(const DisparityImage& image, const Pose2& world_T_robot) {
  Impl& m = *impl_;
  const double res = options_.grid.resolution_m;
  const StereoConfig& sc = sensors_.stereo;
  ++counters_.stereo_frames;

  // 3D points: robot frame, then world frame.
  stereo::ReprojectDisparity(image, m.model, &m.points);
  counters_.stereo_points += static_cast<long>(m.points.cloud.size());
  stereo::RobotToWorld(m.points.cloud, world_T_robot, &m.world_cloud);
  ExtractColumns(m.points, m.model, m.column_options, &m.columns);

  // Obstacle points into the OcTree (endpoints only, deduplicated by voxel key), and the
  // top of each cell's column this frame into the cell's height statistics.
  m.keys.clear();
  const double fb = sc.focal_px * sc.baseline_m;
  for (size_t i = 0; i < m.world_cloud.size(); ++i) {
    const pcl::PointXYZ& p = m.world_cloud[i];
    if (p.z <= options_.floor_margin_m || p.z >= sensors_.robot.height_m) continue;
    if (fb / m.points.disparity_px[i] > options_.stereo_max_range_m) continue;
    if (stereo::ClassifyPixel(m.model, m.points.row[i], m.points.disparity_px[i],
                              options_.floor_sigma_k) != stereo::PixelKind::kAboveFloor) {
      continue;
    }
    octomap::OcTreeKey key;
    if (octree_->coordToKeyChecked(p.x, p.y, p.z, key)) m.keys.insert(key);
  }
  m.column_top.clear();
  // Key k of an OcTree voxel spans [(k - 32768) res, (k - 32767) res): the same cells as
  // the 2D grid, so a voxel column is exactly one grid cell.
  constexpr int center = 32768;
  for (const octomap::OcTreeKey& key : m.keys) {
    octree_->updateNode(key, true, /*lazy_eval=*/true);
    const CellIndex c{static_cast<int>(key[0]) - center, static_cast<int>(key[1]) - center};
    const float z = static_cast<float>(octree_->keyToCoord(key[2]));
    auto [it, inserted] = m.column_top.emplace(CellKey(c), z);
    if (!inserted) it->second = std::max(it->second, z);
  }
  counters_.obstacle_voxels_inserted += static_cast<long>(m.keys.size());
  for (const auto& [key, top] : m.column_top) {
    const CellIndex c{static_cast<int32_t>(key >> 32), static_cast<int32_t>(key & 0xffffffffu)};
    grid_.Mutable(c).height.Add(top);
  }

  // Rays, one wedge per column (Sec. II-B.1), with the visibility check (Sec. III).
  const Eigen::Vector2d origin = world_T_robot * Eigen::Vector2d(sc.mount.x, sc.mount.y);
  m.scratch.Reset(WorldToCell(origin, res), m.scratch_radius);
  const double width = 2.0 * M_PI / sc.width;
  const double H = sc.mount.z;
  const double k_sigma = options_.visibility_sigma_factor;
  const VisibilityMode mode = options_.visibility;
  for (int col = 0; col < sc.width; ++col) {
    const StereoColumn& column = m.columns[col];
    const double bearing = world_T_robot.theta + m.model.ColumnBearing(col);
    if (!column.has_obstacle && !column.has_floor) {
      // No range measurement in this direction: only the counts grow.
      ForEachWedgeCell(origin, bearing, width, options_.no_return_range_m, res,
                       [&](const CellIndex& c, double) { m.scratch.Mark(c, kNoMeasurement); });
      continue;
    }
    // An obstacle beyond the stereo's mapping range still says the space before it is free.
    const bool occupied = column.has_obstacle && column.range_m <= options_.stereo_max_range_m;
    // With floor points only (beyond the paper, option floor_free_evidence), free space
    // reaches the farthest floor point, and the line of sight ends on the floor (h = 0).
    if (!column.has_obstacle && !options_.floor_free_evidence) {
      ForEachWedgeCell(origin, bearing, width, options_.no_return_range_m, res,
                       [&](const CellIndex& c, double) { m.scratch.Mark(c, kNoMeasurement); });
      continue;
    }
    const double free_end = column.has_obstacle
                                ? std::min(column.range_min_m, options_.stereo_max_range_m)
                                : column.floor_far_m;
    const double reach = occupied ? column.range_max_m : free_end;
    const double d = column.has_obstacle ? column.range_m : column.floor_far_m;
    const double h = column.has_obstacle ? column.height_m : 0.0;
    m.ray_cells.clear();
    ForEachWedgeCell(origin, bearing, width, reach, res,
                     [&](const CellIndex& c, double t) { m.ray_cells.emplace_back(c, t); });

    // Eq. (3): an old obstacle at range d1 does not conflict with this observation when
    // mu + 2 sigma <= (h - H) d1 / d + H, i.e. it lies below the line of sight.
    auto below_line_of_sight = [&](const MapCell& mc, double d1) {
      return mc.height.mean_m + k_sigma * mc.height.sigma() <= (h - H) * d1 / d + H;
    };
    auto is_old_obstacle = [&](const MapCell& mc) {
      return mc.height.n > 0 && stereo_bayes_.Classify(mc.stereo) == CellClass::kObstacle;
    };
    bool skip_free = false;
    if (mode == VisibilityMode::kRay) {
      bool any = false;
      bool all_below = true;
      for (const auto& [c, t] : m.ray_cells) {
        if (t >= free_end) continue;
        const MapCell& mc = grid_.Get(c);
        if (!is_old_obstacle(mc)) continue;
        any = true;
        if (!below_line_of_sight(mc, t)) {
          all_below = false;
          break;
        }
      }
      skip_free = any && all_below;
      if (skip_free) ++counters_.stereo_rays_skipped;
    }
    for (const auto& [c, t] : m.ray_cells) {
      if (t < free_end) {
        if (skip_free) {
          ++counters_.stereo_cells_skipped;
          continue;
        }
        if (mode == VisibilityMode::kCell) {
          const MapCell& mc = grid_.Get(c);
          if (is_old_obstacle(mc) && below_line_of_sight(mc, t)) {
            ++counters_.stereo_cells_skipped;
            continue;
          }
        }
        m.scratch.Mark(c, kFreeEvent);
      } else if (occupied) {
        m.scratch.Mark(c, kOccupiedEvent);
      }
    }
    if (!column.has_obstacle) {
      // Beyond the floor evidence nothing was measured (a textureless object, perhaps).
      ForEachWedgeCell(origin, bearing, width, options_.no_return_range_m, res,
                       [&](const CellIndex& c, double t) {
                         if (t > free_end) m.scratch.Mark(c, kNoMeasurement);
                       });
    }
  }
  m.scratch.ForEach([&](const CellIndex& c, Event e) {
    LayerCell& cell = grid_.Mutable(c).stereo;
    switch (e) {
      case kOccupiedEvent:
        stereo_bayes_.Occupied(&cell);
        break;
      case kFreeEvent:
        stereo_bayes_.Free(&cell);
        break;
      case kNoMeasurement:
        stereo_bayes_.NoMeasurement(&cell);
        break;
      case kNoEvent:
        break;
    }
  });
}

void MapBuilder::InsertScan(const LaserRecord& scan, const Pose2& world_T_robot) {
  Impl& m = *impl_;
  const double res = options_.grid.resolution_m;
  const LrfConfig& lrf = sensors_.lrf;
  ++counters_.lrf_scans;
  const Pose2 world_T_lrf = world_T_robot * lrf.mount.planar();
  const Eigen::Vector2d origin = world_T_lrf.translation();
  m.scratch.Reset(WorldToCell(origin, res), m.scratch_radius);
  const double width = std::fabs(lrf.angle_increment_rad);
  const double hw = options_.lrf_range_halfwidth_m;
  const size_t n = std::min(scan.ranges_m.size(), static_cast<size_t>(lrf.beams));
  for (size_t i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i];
    const double bearing = world_T_lrf.theta + lrf.BeamBearing(static_cast<int>(i));
    if (!lrf.IsReturn(r)) {
      ForEachWedgeCell(origin, bearing, width, options_.no_return_range_m, res,
                       [&](const CellIndex& c, double) { m.scratch.Mark(c, kNoMeasurement); });
    } else if (r > options_.lrf_max_range_m) {
      ForEachWedgeCell(origin, bearing, width, options_.lrf_max_range_m, res,
                       [&](const CellIndex& c, double) { m.scratch.Mark(c, kFreeEvent); });
    } else {
      ForEachWedgeCell(origin, bearing, width, r + hw, res, [&](const CellIndex& c, double t) {
        m.scratch.Mark(c, t < r - hw ? kFreeEvent : kOccupiedEvent);
      });
    }
  }
  m.scratch.ForEach([&](const CellIndex& c, Event e) {
    LayerCell& cell = grid_.Mutable(c).lrf;
    switch (e) {
      case kOccupiedEvent:
        lrf_bayes_.Occupied(&cell);
        break;
      case kFreeEvent:
        lrf_bayes_.Free(&cell);
        break;
      case kNoMeasurement:
        lrf_bayes_.NoMeasurement(&cell);
        break;
      case kNoEvent:
        break;
    }
  });
}

CellClass MapBuilder::StereoClass(const CellIndex& c) const {
  return stereo_bayes_.Classify(grid_.Get(c).stereo);
}
CellClass MapBuilder::LrfClass(const CellIndex& c) const {
  return lrf_bayes_.Classify(grid_.Get(c).lrf);
}
double MapBuilder::StereoProbability(const CellIndex& c) const {
  return stereo_bayes_.Probability(grid_.Get(c).stereo);
}
double MapBuilder::LrfProbability(const CellIndex& c) const {
  return lrf_bayes_.Probability(grid_.Get(c).lrf);
}

bool MapBuilder::Free(const CellIndex& c) const {
  const MapCell& mc = grid_.Get(c);
  return FusedFree(stereo_bayes_.Classify(mc.stereo), lrf_bayes_.Classify(mc.lrf),
                   sensors_.has_stereo);
}

bool MapBuilder::Observed(const CellIndex& c) const {
  const MapCell& mc = grid_.Get(c);
  return mc.stereo.count > 0 || mc.lrf.count > 0;
}

void MapBuilder::FreeSpaceBlock(const CellBox& block, std::vector<uint8_t>* out) const {
  out->resize(static_cast<size_t>(block.width()) * block.height());
  size_t i = 0;
  for (int y = block.min.y; y <= block.max.y; ++y) {
    for (int x = block.min.x; x <= block.max.x; ++x) {
      const CellIndex c{x, y};
      const MapCell& mc = grid_.Get(c);
      uint8_t v = 205;
      if (mc.stereo.count > 0 || mc.lrf.count > 0) {
        v = FusedFree(stereo_bayes_.Classify(mc.stereo), lrf_bayes_.Classify(mc.lrf),
                      sensors_.has_stereo)
                ? 254
                : 0;
      }
      (*out)[i++] = v;
    }
  }
}

CellBox MapBuilder::Window(const Pose2& world_T_robot) const {
  return WindowAround(world_T_robot.translation(), options_.grid.window_cells,
                      options_.grid.resolution_m);
}

void MapBuilder::ForgetOutside(const CellBox& keep) {
  grid_.EraseTilesOutside(keep);
  const double res = options_.grid.resolution_m;
  std::vector<octomap::OcTreeKey> outside;
  for (auto it = octree_->begin_leafs(), end = octree_->end_leafs(); it != end; ++it) {
    const CellIndex c = WorldToCell({it.getX(), it.getY()}, res);
    if (!keep.Contains(c)) outside.push_back(it.getKey());
  }
  for (const auto& key : outside) octree_->deleteNode(key);
}

void MapBuilder::Finish() {
  octree_->updateInnerOccupancy();
  octree_->prune();
}

}  // namespace omninav::mapping
