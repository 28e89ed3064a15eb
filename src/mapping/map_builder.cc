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

  // `level` (1..BayesUpdater::kLevels) is the strength of an occupied event; a cell keeps
  // its strongest event, and the strongest level among its occupied events.
  void Mark(const CellIndex& c, Event e, int level = BayesUpdater::kLevels) {
    const int x = c.x - origin_.x;
    const int y = c.y - origin_.y;
    if (x < 0 || y < 0 || x >= side_ || y >= side_) return;
    const int idx = y * side_ + x;
    uint8_t& v = cells_[idx];
    if (v == 0) touched_.push_back(idx);
    const uint8_t coded =
        static_cast<uint8_t>(e == kOccupiedEvent ? kOccupiedEvent + level : static_cast<int>(e));
    v = std::max(v, coded);
  }

  template <typename F>
  void ForEach(F&& f) const {
    for (int idx : touched_) {
      const uint8_t v = cells_[idx];
      const Event e = v >= kOccupiedEvent ? kOccupiedEvent : static_cast<Event>(v);
      f(CellIndex{origin_.x + idx % side_, origin_.y + idx / side_}, e,
        v > kOccupiedEvent ? v - kOccupiedEvent : BayesUpdater::kLevels);
    }
  }

 private:
  std::vector<uint8_t> cells_;
  std::vector<int> touched_;
  CellIndex origin_;
  int side_ = 0;
};

// What one direction of an observation says along its ray: free before `free_end`, and,
// when `occupied`, an obstacle in [free_end, occ_end] (the paper's [R_min, R_max]).
struct Span {
  bool measured = false;  // false: no range measurement in this direction
  bool occupied = false;
  double free_end = 0.0;
  double occ_start = 0.0;  // cells in [free_end, occ_start) get no event
  double occ_end = 0.0;
  double range = 0.0;         // the measured range, for telling surfaces apart
  double same_surface = 0.0;  // ranges of two neighbours closer than this are one surface
};

// The span of a sub-ray a fraction w in (0, 0.5] of the way from direction a towards its
// neighbour b: on one surface, the ranges are interpolated; across a range jump (an
// object's edge) or next to a direction without measurement, only the space before the
// nearer of the two is free and nothing is marked occupied, because the sub-ray may pass
// beside the object or hit the nearer one.
Span BlendSpan(const Span& a, const Span& b, double w) {
  if (!b.measured)
    return {true, false, a.free_end, a.free_end, a.free_end, a.range, a.same_surface};
  const bool one_surface = a.occupied && b.occupied &&
                           std::fabs(a.range - b.range) <= std::max(a.same_surface, b.same_surface);
  if (one_surface) {
    return {true,
            true,
            a.free_end + w * (b.free_end - a.free_end),
            a.occ_start + w * (b.occ_start - a.occ_start),
            a.occ_end + w * (b.occ_end - a.occ_end),
            a.range + w * (b.range - a.range),
            a.same_surface};
  }
  const double free_end = std::min(a.free_end, b.free_end);
  return {true, false, free_end, free_end, free_end, a.range, a.same_surface};
}

// Calls f(cell, t_mid, span) for the cells of the wedge of angular `width` around
// `bearing` (direction `mid`, between neighbours `before` at bearing - width and `after`
// at bearing + width): one central ray from the origin with `mid` itself, and, beyond the
// distance where the wedge grows wider than a cell, more rays with blended spans, so that
// far cells between two directions are neither missed nor wrongly cleared. Cells may be
// visited more than once; `reach(span)` is how far a ray goes.
template <typename Reach, typename F>
void ForEachWedgeCell(const Eigen::Vector2d& origin, double bearing, double width,
                      const Span& before, const Span& mid, const Span& after, double resolution,
                      Reach&& reach, F&& f) {
  auto cast = [&](double angle, double t_start, const Span& span) {
    const double max_range = reach(span);
    if (t_start >= max_range) return;
    for (GridRayIterator it(origin, {std::cos(angle), std::sin(angle)}, max_range, resolution);
         !it.done(); it.Next()) {
      if (it.t_exit() <= t_start) continue;
      f(it.cell(), it.t_mid(), span);
    }
  };
  cast(bearing, 0.0, mid);
  const double far = reach(mid);
  const int n = std::min(static_cast<int>(std::ceil(width * far / resolution)), 16);
  if (n <= 1) return;
  const double t_split = resolution / width;
  for (int j = 0; j < n; ++j) {
    const double u = (j + 0.5) / n - 0.5;  // in (-0.5, 0.5)
    if (u == 0.0) continue;
    cast(bearing + u * width, t_split, BlendSpan(mid, u < 0 ? before : after, std::fabs(u)));
  }
}

// Applies one observation's staged events to one layer by Bayes' rule.
void ApplyEvents(const EventScratch& scratch, const BayesUpdater& bayes, LayerCell MapCell::*layer,
                 TiledGrid<MapCell>* grid) {
  scratch.ForEach([&](const CellIndex& c, Event e, int level) {
    LayerCell& cell = grid->Mutable(c).*layer;
    switch (e) {
      case kOccupiedEvent:
        bayes.Occupied(&cell, level);
        break;
      case kFreeEvent:
        bayes.Free(&cell);
        break;
      case kNoMeasurement:
        bayes.NoMeasurement(&cell);
        break;
      case kNoEvent:
        break;
    }
  });
}

struct RayCell {
  CellIndex cell;
  double t;
  double free_end;
  bool occupied;
};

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
  std::vector<RayCell> ray_cells;
  std::vector<Span> spans;
  std::vector<uint8_t> kinds;               // per point: stereo::PixelKind
  std::vector<uint8_t> insert;              // per point: goes into the OcTree
  std::vector<std::vector<int>> by_column;  // obstacle point indices per column
  octomap::KeySet keys;
  struct ColumnExtent {
    float top;
    float bottom;
    bool below_plane;  // a voxel just below the LRF's scan height
    bool above_plane;  // and one just above: material across the scan plane
  };
  std::unordered_map<uint64_t, ColumnExtent> column_extent;
  std::vector<std::vector<std::pair<float, float>>> sight;  // per column: (rho, z) seen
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
  // 3D points (one per matched pixel): robot frame, then world frame.
  stereo::ReprojectDisparity(image, m.model, &m.points);
  // A frame with (almost) no match at all is a failed camera or matcher, not a world
  // without texture: it must not count as "observed, no measurement" everywhere.
  if (static_cast<double>(m.points.cloud.size()) <
      options_.stereo_blank_share * static_cast<double>(image.data.size())) {
    ++counters_.stereo_frames_blank;
    return;
  }
  ++counters_.stereo_frames;
  counters_.stereo_points += static_cast<long>(m.points.cloud.size());
  ExtractColumns(m.points, m.model, m.column_options, &m.columns, &m.kinds);
  // Obstacle points: clearly above the floor, below the robot's height, within range.
  const double fb = sc.focal_px * sc.baseline_m;
  m.insert.assign(m.points.cloud.size(), 0);
  for (auto& v : m.by_column) v.clear();
  m.by_column.resize(sc.width);
  for (size_t i = 0; i < m.points.cloud.size(); ++i) {
    const float z = m.points.cloud[i].z;
    if (z <= options_.floor_margin_m || z >= sensors_.robot.height_m) continue;
    if (fb / m.points.disparity_px[i] > options_.stereo_max_range_m) continue;
    if (m.kinds[i] != static_cast<uint8_t>(stereo::PixelKind::kAboveFloor)) continue;
    m.insert[i] = 1;
    m.by_column[m.points.column[i]].push_back(static_cast<int>(i));
  }
  if (options_.stereo_snap_to_range) {
    // Beyond the paper: the pixels of one surface in a column measure its range together,
    // so each run of pixels within one range interval of its nearest is placed at the run's
    // mean range, and a pixel with no other in its interval (a mismatch) is left out. Their
    // own noisy ranges would scatter voxels - and heights - in front of and behind every
    // surface, which the visibility check and the fusion would take for obstacles.
    for (int col = 0; col < sc.width; ++col) {
      std::vector<int>& idx = m.by_column[col];
      std::sort(idx.begin(), idx.end(), [&](int a, int b) {
        return m.points.disparity_px[a] > m.points.disparity_px[b];  // nearest first
      });
      for (size_t first = 0; first < idx.size();) {
        const double far =
            m.model.RhoInterval(m.points.disparity_px[idx[first]], options_.stereo_range_k).second;
        size_t last = first;
        double sum_d = 0.0;
        while (last < idx.size() && fb / m.points.disparity_px[idx[last]] <= far) {
          sum_d += m.points.disparity_px[idx[last]];
          ++last;
        }
        const int n = static_cast<int>(last - first);
        const float mean_d = static_cast<float>(sum_d / n);
        // Only a surface that stands up is one range: a table top seen from above spreads
        // over its depth for real, its range growing row by row. Upright: the depth change
        // that a line fitted to range over row predicts across the run is less than the
        // run's height.
        float z_lo = 1e9f, z_hi = -1e9f;
        double sr = 0.0, srr = 0.0, sq = 0.0, srq = 0.0;
        int row_lo = 1 << 30, row_hi = -1;
        for (size_t k = first; k < last; ++k) {
          const int i = idx[k];
          z_lo = std::min(z_lo, m.points.cloud[i].z);
          z_hi = std::max(z_hi, m.points.cloud[i].z);
          const double r = m.points.row[i];
          const double q = fb / m.points.disparity_px[i];
          sr += r;
          srr += r * r;
          sq += q;
          srq += r * q;
          row_lo = std::min(row_lo, static_cast<int>(r));
          row_hi = std::max(row_hi, static_cast<int>(r));
        }
        const double var_r = srr - sr * sr / n;
        const double slope = var_r > 1e-9 ? (srq - sr * sq / n) / var_r : 0.0;
        const bool upright = std::fabs(slope) * (row_hi - row_lo) <= z_hi - z_lo;
        for (size_t k = first; k < last; ++k) {
          const int i = idx[k];
          if (n < options_.stereo_min_support) {
            m.insert[i] = 0;
            continue;
          }
          if (!upright) continue;
          const Eigen::Vector3d p = m.model.Reproject(m.points.row[i], col, mean_d);
          m.points.cloud[i] = pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                            static_cast<float>(p.z()));
        }
        first = last;
      }
    }
  }
  stereo::RobotToWorld(m.points.cloud, world_T_robot, &m.world_cloud);

  // Obstacle points into the OcTree (endpoints only, deduplicated by voxel key), and the
  // top and bottom of each cell's column this frame into the cell's height statistics.
  m.keys.clear();
  for (size_t i = 0; i < m.world_cloud.size(); ++i) {
    if (!m.insert[i]) continue;
    const pcl::PointXYZ& p = m.world_cloud[i];
    octomap::OcTreeKey key;
    if (octree_->coordToKeyChecked(p.x, p.y, p.z, key)) m.keys.insert(key);
  }
  m.column_extent.clear();
  // Key k of an OcTree voxel spans [(k - 32768) res, (k - 32767) res): the same cells as
  // the 2D grid, so a voxel column is exactly one grid cell.
  constexpr int center = 32768;
  const double plane = sensors_.lrf.mount.z;
  for (const octomap::OcTreeKey& key : m.keys) {
    octree_->updateNode(key, true, /*lazy_eval=*/true);
    const CellIndex c{static_cast<int>(key[0]) - center, static_cast<int>(key[1]) - center};
    const float z = static_cast<float>(octree_->keyToCoord(key[2]));
    // The voxels just below and just above the LRF's scan height.
    const bool below = z < plane && z > plane - res;
    const bool above = z > plane && z < plane + res;
    auto [it, inserted] =
        m.column_extent.emplace(CellKey(c), Impl::ColumnExtent{z, z, below, above});
    if (!inserted) {
      it->second.top = std::max(it->second.top, z);
      it->second.bottom = std::min(it->second.bottom, z);
      it->second.below_plane = it->second.below_plane || below;
      it->second.above_plane = it->second.above_plane || above;
    }
  }
  counters_.obstacle_voxels_inserted += static_cast<long>(m.keys.size());
  for (const auto& [key, extent] : m.column_extent) {
    const CellIndex c{static_cast<int32_t>(key >> 32), static_cast<int32_t>(key & 0xffffffffu)};
    HeightStats& h = grid_.Mutable(c).height;
    h.Add(extent.top, extent.bottom);
    if (extent.below_plane && extent.above_plane && h.at_plane_n < UINT16_MAX) ++h.at_plane_n;
  }

  // Rays, one wedge per column (Sec. II-B.1), with the visibility check (Sec. III).
  const Eigen::Vector2d origin = world_T_robot * Eigen::Vector2d(sc.mount.x, sc.mount.y);
  m.scratch.Reset(WorldToCell(origin, res), m.scratch_radius);
  const double width = 2.0 * M_PI / sc.width;
  const double H = sc.mount.z;
  const double k_sigma = options_.visibility_sigma_factor;
  const VisibilityMode mode = options_.visibility;
  // What each column says, as spans.
  const double lrf_plane = sensors_.lrf.mount.z;
  m.spans.resize(sc.width);
  for (int col = 0; col < sc.width; ++col) {
    const StereoColumn& column = m.columns[col];
    Span& span = m.spans[col];
    span = Span{};
    if (column.has_obstacle) {
      // Like costmap_2d's obstacle_range and raytrace_range: an obstacle is marked only when
      // near enough for its range interval to be tight; one farther away, up to the mapping
      // range, still says the space before it is free.
      span.measured = true;
      span.occupied = column.range_m <= options_.stereo_obstacle_range_m;
      span.free_end = std::min(column.range_min_m, options_.stereo_max_range_m);
      span.occ_start = span.free_end;
      span.occ_end = span.occupied ? column.range_max_m : span.free_end;
      span.range = column.range_m;
      span.same_surface = column.range_max_m - column.range_min_m;
      if (span.occupied && options_.lrf_resolves_stereo_range &&
          column.height_m <= lrf_plane + res) {
        // Beyond the paper: the stereo saw this obstacle down to the LRF's scan height, and
        // the LRF layer has an obstacle inside its range interval: the same surface, whose
        // range the LRF knows to a few centimetres. The stereo's detection is put there
        // instead of over its whole interval.
        const double bearing = world_T_robot.theta + m.model.ColumnBearing(col);
        for (GridRayIterator it(origin, {std::cos(bearing), std::sin(bearing)}, column.range_max_m,
                                res);
             !it.done(); it.Next()) {
          if (it.t_exit() < column.range_min_m) continue;
          if (lrf_bayes_.Classify(grid_.Get(it.cell()).lrf) == CellClass::kObstacle) {
            span.free_end = span.occ_start = std::max(span.free_end, it.t_enter() - res);
            span.occ_end = std::min(span.occ_end, it.t_exit() + res);
            span.range = it.t_mid();
            ++counters_.stereo_ranges_from_lrf;
            break;
          }
        }
      }
    } else if (column.has_floor && options_.floor_free_evidence) {
      // Beyond the paper: with floor points only, free space reaches the farthest of them.
      span.measured = true;
      span.free_end = span.occ_start = span.occ_end = span.range = column.floor_far_m;
    }
  }
  auto free_reach = [](const Span& s) { return s.occupied ? s.occ_end : s.free_end; };
  auto count_reach = [&](const Span&) { return options_.no_return_range_m; };
  for (int col = 0; col < sc.width; ++col) {
    const StereoColumn& column = m.columns[col];
    const Span& span = m.spans[col];
    const Span& before = m.spans[(col + sc.width - 1) % sc.width];
    const Span& after = m.spans[(col + 1) % sc.width];
    const double bearing = world_T_robot.theta + m.model.ColumnBearing(col);
    if (!span.measured || !column.has_obstacle) {
      // No range measurement in this direction, or nothing measured beyond the floor
      // evidence (a textureless object, perhaps): the counts grow.
      const double from = span.measured ? span.free_end : 0.0;
      ForEachWedgeCell(origin, bearing, width, before, Span{}, after, res, count_reach,
                       [&](const CellIndex& c, double t, const Span&) {
                         if (t > from) m.scratch.Mark(c, kNoMeasurement);
                       });
      if (!span.measured) continue;
    }
    // The line of sight of eq. (3) ends at the obstacle's lowest point seen at R, or on the
    // floor at the farthest floor point.
    const double d = span.range;
    const double h = column.has_obstacle ? column.height_m : 0.0;
    // Beyond the paper (option stereo_interval_ref_m): a detection spread over a wide
    // interval says less about each of its cells.
    int occupied_level = BayesUpdater::kLevels;
    if (options_.stereo_interval_ref_m > 0.0 && span.occupied) {
      const double share = options_.stereo_interval_ref_m / (span.occ_end - span.free_end);
      occupied_level = std::clamp(static_cast<int>(std::lround(share * BayesUpdater::kLevels)), 1,
                                  BayesUpdater::kLevels);
    }
    m.ray_cells.clear();
    ForEachWedgeCell(origin, bearing, width, before, span, after, res, free_reach,
                     [&](const CellIndex& c, double t, const Span& s) {
                       m.ray_cells.push_back({c, t, s.free_end, s.occupied && t >= s.occ_start});
                     });

    // Eq. (3): an old obstacle at range d1 does not conflict with this observation when
    // mu + 2 sigma <= (h - H) d1 / d + H, i.e. it lies below the line of sight.
    // An old obstacle no taller than the newly seen point (within its spread) is below the
    // line of sight (the line descends from H > h to h); testing mu + 2 sigma against the line
    // there would call the near half of a flat top, seen at a grazing angle from its far half, a
    // conflict.
    auto below_line_of_sight = [&](const MapCell& mc, double d1) {
      return mc.height.mean_m + k_sigma * mc.height.sigma() <= (h - H) * d1 / d + H ||
             mc.height.mean_m - k_sigma * mc.height.sigma() <= h + res;  // res: one voxel
    };
    auto is_old_obstacle = [&](const MapCell& mc) {
      // Recognised: an obstacle in the stereo layer whose height was measured often enough
      // to be trusted (a single far, noisy view leaves blur that eq. (3) would mistake for an
      // obstacle in front).
      return mc.height.n >= options_.visibility_min_heights &&
             stereo_bayes_.Classify(mc.stereo) == CellClass::kObstacle;
    };
    bool skip_free = false;
    if (mode == VisibilityMode::kRay) {
      bool any = false;
      bool all_below = true;
      // Old obstacles closer to R than one pixel's range uncertainty may be this obstacle
      // itself, blurred by earlier views: not obstacles in front of it.
      const double blur =
          column.has_obstacle
              ? column.range_m - m.model
                                     .RhoInterval(m.model.DisparityFromRho(column.range_m),
                                                  options_.stereo_range_k)
                                     .first
              : 0.0;
      for (const RayCell& rc : m.ray_cells) {
        if (rc.t >= std::min(rc.free_end, span.range - blur)) continue;
        const MapCell& mc = grid_.Get(rc.cell);
        if (!is_old_obstacle(mc)) continue;
        if (below_line_of_sight(mc, rc.t)) {
          any = true;
        } else if (mc.height.n >= options_.visibility_conflict_heights) {
          // Only an obstacle measured often enough overrules the others: a few heights may
          // be the blur of an obstacle behind.
          all_below = false;
          break;
        }
      }
      skip_free = any && all_below;
      if (skip_free) ++counters_.stereo_rays_skipped;
    }
    for (const RayCell& rc : m.ray_cells) {
      if (rc.t < rc.free_end) {
        if (skip_free) {
          ++counters_.stereo_cells_skipped;
          continue;
        }
        if (mode == VisibilityMode::kCell) {
          const MapCell& mc = grid_.Get(rc.cell);
          if (is_old_obstacle(mc) && below_line_of_sight(mc, rc.t)) {
            ++counters_.stereo_cells_skipped;
            continue;
          }
        }
        m.scratch.Mark(rc.cell, kFreeEvent);
      } else if (rc.occupied) {
        m.scratch.Mark(rc.cell, kOccupiedEvent, occupied_level);
      }
    }
  }
  ApplyEvents(m.scratch, stereo_bayes_, &MapCell::stereo, &grid_);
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
  const int n = static_cast<int>(std::min(scan.ranges_m.size(), static_cast<size_t>(lrf.beams)));
  m.spans.resize(n);
  for (int i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i];
    Span& span = m.spans[i];
    span = Span{};
    if (!lrf.IsReturn(r)) continue;
    span.measured = true;
    span.range = r;
    span.same_surface = 0.1 + 0.1 * r;
    if (r > options_.lrf_max_range_m) {
      span.free_end = span.occ_start = span.occ_end = options_.lrf_max_range_m;  // clears only
    } else {
      span.occupied = true;
      span.free_end = span.occ_start = r - hw;
      span.occ_end = r + hw;
    }
  }
  // Grazing incidence (beyond the paper): a beam that runs almost along the surface it hits
  // passes within a cell of that surface long before the hit, through cells the surface
  // partly fills. Where both neighbouring hits say the surface runs at a small angle alpha
  // to the beam, the free part stops res / sin(alpha) short of the hit.
  auto hit_point = [&](int i) {
    const double b = lrf.BeamBearing(i);
    return Eigen::Vector2d(scan.ranges_m[i] * std::cos(b), scan.ranges_m[i] * std::sin(b));
  };
  for (int i = 0; i < n; ++i) {
    Span& span = m.spans[i];
    if (!span.occupied) continue;
    const Eigen::Vector2d p = hit_point(i);
    const Eigen::Vector2d beam = p.normalized();
    double sin_alpha = 1.0;  // the larger of the two neighbours' (the less grazing)
    bool both = true;
    double best = 0.0;
    for (int j : {i - 1, i + 1}) {
      if (j < 0 || j >= n || !m.spans[j].occupied) {
        both = false;
        break;
      }
      const Eigen::Vector2d along = (hit_point(j) - p).normalized();
      best = std::max(best, std::fabs(beam.x() * along.y() - beam.y() * along.x()));
    }
    if (both) sin_alpha = std::max(best, 1e-3);
    span.free_end = std::max(0.0, span.free_end - res / sin_alpha + res);
  }
  auto free_reach = [](const Span& s) { return s.occupied ? s.occ_end : s.free_end; };
  auto count_reach = [&](const Span&) { return options_.no_return_range_m; };
  const Span none;
  for (int i = 0; i < n; ++i) {
    const double bearing = world_T_lrf.theta + lrf.BeamBearing(i);
    const Span& before = i > 0 ? m.spans[i - 1] : none;
    const Span& after = i + 1 < n ? m.spans[i + 1] : none;
    if (!m.spans[i].measured) {
      ForEachWedgeCell(
          origin, bearing, width, before, m.spans[i], after, res, count_reach,
          [&](const CellIndex& c, double, const Span&) { m.scratch.Mark(c, kNoMeasurement); });
      continue;
    }
    ForEachWedgeCell(origin, bearing, width, before, m.spans[i], after, res, free_reach,
                     [&](const CellIndex& c, double t, const Span& s) {
                       if (t < s.free_end) {
                         m.scratch.Mark(c, kFreeEvent);
                       } else if (s.occupied && t >= s.occ_start) {
                         m.scratch.Mark(c, kOccupiedEvent);
                       }
                     });
  }
  ApplyEvents(m.scratch, lrf_bayes_, &MapCell::lrf, &grid_);
}

bool MapBuilder::FreeOf(const MapCell& mc) const {
  CellClass stereo = stereo_bayes_.Classify(mc.stereo);
  const CellClass lrf = lrf_bayes_.Classify(mc.lrf);
  // Beyond the paper (option fusion_height_check): where the LRF sees free space, a stereo
  // obstacle with material across the LRF's scan plane in most of the stereo's views of the
  // cell is one the LRF would see: it is the blur of the stereo's range intervals. Table
  // tops and seats above thin legs, and low boxes, which the LRF cannot see, are not
  // affected.
  if (options_.fusion_height_check && stereo == CellClass::kObstacle && lrf == CellClass::kFree &&
      2 * mc.height.at_plane_n > mc.height.n) {
    stereo = CellClass::kUndecidedWithObservation;
  }
  return FusedFree(stereo, lrf, sensors_.has_stereo);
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
  return FreeOf(mc);
}

bool MapBuilder::Observed(const CellIndex& c) const {
  const MapCell& mc = grid_.Get(c);
  return mc.stereo.touched || mc.lrf.touched;
}

void MapBuilder::FreeSpaceBlock(const CellBox& block, std::vector<uint8_t>* out) const {
  out->resize(static_cast<size_t>(block.width()) * block.height());
  size_t i = 0;
  for (int y = block.min.y; y <= block.max.y; ++y) {
    for (int x = block.min.x; x <= block.max.x; ++x) {
      const CellIndex c{x, y};
      const MapCell& mc = grid_.Get(c);
      uint8_t v = 205;
      if (mc.stereo.touched || mc.lrf.touched) {
        v = FreeOf(mc) ? 254 : 0;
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
  // Rebuild the OcTree from the leaves inside the kept block (deleting nodes one by one
  // from a lazily updated tree is not supported by OctoMap).
  const double res = options_.grid.resolution_m;
  auto kept = std::make_unique<octomap::OcTree>(res);
  const octomap::point3d min(static_cast<float>(keep.min.x * res),
                             static_cast<float>(keep.min.y * res), -1000.0f);
  const octomap::point3d max(static_cast<float>((keep.max.x + 1) * res),
                             static_cast<float>((keep.max.y + 1) * res), 1000.0f);
  for (auto it = octree_->begin_leafs_bbx(min, max), end = octree_->end_leafs_bbx(); it != end;
       ++it) {
    const double size = it.getSize();
    const int n = static_cast<int>(std::lround(size / res));
    const octomap::point3d c = it.getCoordinate();
    // A pruned leaf stands for n^3 voxels.
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int k = 0; k < n; ++k) {
          const octomap::point3d p(static_cast<float>(c.x() - size / 2 + (a + 0.5) * res),
                                   static_cast<float>(c.y() - size / 2 + (b + 0.5) * res),
                                   static_cast<float>(c.z() - size / 2 + (k + 0.5) * res));
          kept->setNodeValue(p, it->getLogOdds(), /*lazy_eval=*/true);
        }
  }
  kept->updateInnerOccupancy();
  octree_ = std::move(kept);
}

void MapBuilder::Finish() {
  octree_->updateInnerOccupancy();
  octree_->prune();
}

}  // namespace omninav::mapping
