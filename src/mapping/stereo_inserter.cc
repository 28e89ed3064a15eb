// The stereo inserter, step by step (Sec. II-B.1 and III): reproject the disparity image,
// pick the obstacle points, snap each surface's pixels to its range, update the tree's
// columns (hits where the points fall, misses where lines of sight pass through voxels in
// front of their ranges), build each column's span (its range interval; the LRF's range
// where it resolves it), cast the wedges with the visibility check of eq. (3),
// apply the events to the stereo layer.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <tuple>
#include <vector>

#include "column_update.h"
#include "omninav/mapping/height_tree.h"
#include "omninav/mapping/inserters.h"
#include "omninav/mapping/occupancy_map.h"
#include "omninav/mapping/stereo_columns.h"
#include "omninav/mapping/visibility.h"
#include "omninav/stereo/disparity_cloud.h"
#include "ray_casting.h"

namespace omninav::mapping {
namespace {

// A point's horizontal distance from (x, y). Not std::hypot, which guards against an
// overflow that a range cannot reach and costs a library call per point.
double HorizontalRange(const pcl::PointXYZ& p, double x, double y) {
  const double dx = p.x - x, dy = p.y - y;
  return std::sqrt(dx * dx + dy * dy);
}

bool KeyLess(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
  return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
}

struct RayCell {
  CellIndex cell;
  double t;
  double free_end;
  bool occupied;
};

// One matched pixel's line of sight in its column's vertical plane: height H + slope * t at
// horizontal distance t, observed free up to `reach`.
// insert[i]: a point's voxel goes into the tree (kYes), or, from a surface whose range
// interval is too wide for the tree, only when the tree holds nothing in that interval yet.
enum : uint8_t { kNo = 0, kYes = 1, kIfNew = 2 };

struct Sight {
  float slope;
  float reach;   // free up to here: the near end of the range interval
  float clear;   // ... for CoverColumn: a floor pixel's line reaches the floor (its row says
                 // where, exactly), so it is clear up to there
  float beyond;  // its point's range less a cell: clear up to the column's free end if less
};

// How far a column's (or sub-ray's) span says anything: to the end of its obstacle.
double FreeReach(const Span& s) { return s.occupied ? s.occ_end : s.free_end; }

}  // namespace

struct StereoInserter::State {
  explicit State(const StereoConfig& config) : model(config) {}
  MappingOptions options;
  SensorConfig sensors;
  stereo::OmniStereoModel model;
  ColumnOptions column_options;
  stereo::StereoPoints points;
  pcl::PointCloud<pcl::PointXYZ> world_cloud;
  std::vector<StereoColumn> columns;
  Eigen::Vector2d origin{0.0, 0.0};         // the camera in the world (AimColumns)
  std::vector<double> bearings;             // per column: its bearing in the world
  std::vector<Eigen::Vector2d> dirs;        // ... and its unit vector
  std::vector<stereo::PixelKind> kinds;     // per point
  std::vector<uint8_t> insert;              // per point: goes into the OcTree
  std::vector<float> near_m;                // per point: near end of its range interval
  std::vector<float> far_m;                 // ... and far end (runs too wide for the tree)
  std::vector<std::vector<int>> by_column;  // obstacle point indices per column, nearest first
  std::vector<std::vector<Sight>> sights;   // per column
  // LookThrough: one column's lines reaching on (past the n kept, kLinePad slopes that no
  // band starts above), and each level's band's foot (camera: 0).
  static constexpr size_t kLinePad = 4;
  static constexpr float kAboveAll = std::numeric_limits<float>::infinity();
  std::vector<float> live_slope, live_reach;
  struct HeldCell {
    CellIndex cell;
    double t_enter, t_exit;
    uint64_t present;  // CellColumn::column_present
  };
  std::vector<HeldCell> held;  // the cells of the ray the tree holds voxels in
  std::vector<double> band_low;
  std::vector<float> known_near;  // per column: the wide surface last looked up
  std::vector<uint8_t> known;     // ... and whether the tree holds it
  ColumnUpdate update;
  std::vector<Span> spans;
  std::vector<RayCell> ray_cells;
  std::vector<uint8_t> cover_level;              // CastColumn: CoverColumn()
  std::vector<std::pair<double, double>> lines;  // (slope, clear to): the floats, widened once
  std::vector<float> mover_near;  // per column: the nearest mover's near side (DropMovers)
  EventScratch scratch;
  int scratch_radius = 0;
  int update_radius = 0;  // of the column update's dense index: the stereo's range

  double fb() const { return sensors.stereo.focal_px * sensors.stereo.baseline_m; }
  // ForEachWedgeCell for column col's wedge, with `mid` its span and its neighbours' beside.
  template <typename Reach, typename F>
  void ForEachColumnWedgeCell(int col, const Span& mid, Reach&& reach, F&& f) const {
    const int width = sensors.stereo.width;
    ForEachWedgeCell(origin, bearings[col], dirs[col], 2.0 * M_PI / width,
                     spans[(col + width - 1) % width], mid, spans[(col + 1) % width],
                     options.grid.resolution_m, reach, f);
  }

  bool Reproject(const DisparityImage& image, MapCounters* counters);
  void DropMovers(const Pose2& world_T_robot, const std::vector<MoverDisc>& movers,
                  MapCounters* counters);
  void PickObstaclePoints();
  void SnapToRange();
  void SnapRun(int col, size_t first, size_t last);
  void ComputeColumnUpdate(const Pose2& world_T_robot, const OccupancyMap& map);
  void LookThrough(const OccupancyMap& map);
  void GatherSights();
  void LookAlong(int col, const OccupancyMap& map);
  size_t DropEndedLines(double t1, size_t n, float* next_end);
  // LookThrough: the lowest level whose band's top a line of slope s reaches within a cell's
  // [t0, t1] - the first with slope_to(top) >= s (the tops' slopes grow with the level):
  // estimated from the height, then settled by that comparison (64: none).
  template <typename F>
  int LowestLevelReached(float s, double t0, double t1, F&& slope_to) const {
    const double res = options.grid.resolution_m;
    auto top = [&](int l) { return band_low[l] + res; };
    const double z = s * (s >= 0.0f ? t0 : t1);
    int l = static_cast<int>(std::clamp((z - top(0)) / res, 0.0, 64.0));
    while (l > 0 && slope_to(top(l - 1)) >= s) --l;
    while (l < 64 && slope_to(top(l)) < s) ++l;
    return l;
  }
  void ExtractColumns();
  void AimColumns(const Pose2& world_T_robot);
  bool SurfaceInTree(int col, double near, double far, const OccupancyMap& map) const;
  void BuildSpans(const OccupancyMap& map, MapCounters* counters);
  bool TakeLrfRange(int col, const OccupancyMap& map, Span* span);
  void CastColumns(const OccupancyMap& map, MapCounters* counters);
  void CastColumn(int col, const OccupancyMap& map, MapCounters* counters);
  void CountUnmeasured(int col);
  void GatherWedge(int col);
  void MarkWedge(int col, const OccupancyMap& map, MapCounters* counters);
  bool SkipRay(int col, const OccupancyMap& map) const;
  void CoverColumn(int col, double free_end);
  int FreeLevel(double gap) const;
};

StereoInserter::StereoInserter(const MappingOptions& options, const SensorConfig& sensors)
    : s_(std::make_unique<State>(sensors.stereo)) {
  State& s = *s_;
  s.options = options;
  s.sensors = sensors;
  ColumnOptions& co = s.column_options;
  co.floor_margin_m = options.floor_margin_m;
  co.robot_height_m = sensors.robot.height_m;
  co.range_k = options.stereo_range_k;
  co.floor_k = options.floor_sigma_k;
  co.max_range_m = options.stereo_max_range_m;
  co.min_support = options.stereo_min_support;
  co.interval_pixels_max = options.stereo_interval_pixels;
  s.scratch_radius = ScratchRadius(options);
  s.update_radius = DenseRadius(options.stereo_max_range_m, options.grid.resolution_m);
}

StereoInserter::~StereoInserter() = default;

void StereoInserter::Insert(const DisparityImage& image, const Pose2& world_T_robot,
                            OccupancyMap* map, MapCounters* counters,
                            const std::vector<MoverDisc>& movers) {
  State& s = *s_;
  if (!s.Reproject(image, counters)) return;
  s.mover_near.assign(s.sensors.stereo.width, std::numeric_limits<float>::infinity());
  if (!movers.empty()) s.DropMovers(world_T_robot, movers, counters);
  if (s.points.cloud.empty()) return;  // a mover before the camera hid everything
  s.ExtractColumns();
  s.PickObstaclePoints();
  if (s.options.stereo_snap_to_range) s.SnapToRange();
  s.AimColumns(world_T_robot);
  s.ComputeColumnUpdate(world_T_robot, *map);
  map->ApplyColumns(s.update);
  counters->obstacle_voxels_inserted += s.update.HitCount();
  counters->voxels_looked_through += s.update.MissCount();
  s.BuildSpans(*map, counters);
  s.CastColumns(*map, counters);
  map->ApplyStereo(s.scratch);
}

// 3D points, one per matched pixel (robot frame), and each column's summary. A frame with
// (almost) no match at all is a failed camera or matcher, not a world without texture: it
// must not count as "observed, no measurement" everywhere.
bool StereoInserter::State::Reproject(const DisparityImage& image, MapCounters* counters) {
  stereo::ReprojectDisparity(image, model, &points);
  if (static_cast<double>(points.cloud.size()) <
      options.stereo_blank_share * static_cast<double>(image.data.size())) {
    ++counters->stereo_frames_blank;
    return false;
  }
  ++counters->stereo_frames;
  counters->stereo_points += static_cast<long>(points.cloud.size());
  return true;
}

// Issue 17: what a column sees at or beyond the near side of a tracked mover's disc is left
// out - the mover itself, or what it may hide - so that neither the tree nor the stereo
// layer holds where people walk, and the column says nothing beyond the mover (mover_near:
// neither free nor "no measurement" there).
void StereoInserter::State::DropMovers(const Pose2& world_T_robot,
                                       const std::vector<MoverDisc>& movers,
                                       MapCounters* counters) {
  const Eigen::Vector2d camera(sensors.stereo.mount.x, sensors.stereo.mount.y);
  std::vector<MoverDisc> local;  // relative to the camera, robot frame
  for (const MoverDisc& d : movers) {
    local.push_back({world_T_robot.inverse() * d.center - camera, d.radius_m});
  }
  for (int col = 0; col < sensors.stereo.width; ++col) {
    const double b = model.ColumnBearing(col);
    const Eigen::Vector2d u(std::cos(b), std::sin(b));
    for (const MoverDisc& d : local) {
      const std::optional<double> entry = d.Entry(Eigen::Vector2d::Zero(), u);
      if (entry) mover_near[col] = std::min(mover_near[col], static_cast<float>(*entry));
    }
  }
  size_t kept = 0;
  for (size_t i = 0; i < points.cloud.size(); ++i) {
    const double rho = HorizontalRange(points.cloud[i], camera.x(), camera.y());
    const double far = model.RhoInterval(points.disparity_px[i], options.stereo_range_k).second;
    if (std::max(far, rho) >= mover_near[points.column[i]]) continue;
    points.cloud[kept] = points.cloud[i];
    points.row[kept] = points.row[i];
    points.column[kept] = points.column[i];
    points.disparity_px[kept] = points.disparity_px[i];
    ++kept;
  }
  counters->stereo_mover_points += static_cast<long>(points.cloud.size() - kept);
  points.cloud.points.resize(kept);
  points.cloud.width = static_cast<uint32_t>(kept);
  points.cloud.height = 1;
  points.row.resize(kept);
  points.column.resize(kept);
  points.disparity_px.resize(kept);
}

// The camera's position and each column's direction in the world, for every walk along
// them this frame.
void StereoInserter::State::AimColumns(const Pose2& world_T_robot) {
  origin = world_T_robot * Eigen::Vector2d(sensors.stereo.mount.x, sensors.stereo.mount.y);
  bearings.resize(sensors.stereo.width);
  dirs.resize(sensors.stereo.width);
  for (int col = 0; col < sensors.stereo.width; ++col) {
    bearings[col] = world_T_robot.theta + model.ColumnBearing(col);
    dirs[col] = {std::cos(bearings[col]), std::sin(bearings[col])};
  }
}

void StereoInserter::State::ExtractColumns() {
  mapping::ExtractColumns(points, model, column_options, &columns, &kinds, &by_column);
}

// Obstacle points: clearly above the floor, below the robot's height, within range.
void StereoInserter::State::PickObstaclePoints() {
  insert.assign(points.cloud.size(), 0);
  near_m.resize(points.cloud.size());
  far_m.assign(points.cloud.size(), 0.0f);
  for (size_t i = 0; i < points.cloud.size(); ++i) {
    near_m[i] =
        static_cast<float>(model.RhoInterval(points.disparity_px[i], options.stereo_range_k).first);
  }
  // ExtractColumns' obstacle points within range (by_column keeps their order).
  for (std::vector<int>& idx : by_column) {
    size_t kept = 0;
    for (const int i : idx) {
      if (fb() / points.disparity_px[i] > options.stereo_max_range_m) continue;
      insert[i] = kYes;
      idx[kept++] = i;
    }
    idx.resize(kept);
  }
}

// Beyond the paper (option stereo_snap_to_range): the pixels of one surface in a column
// measure its range together, so each run of pixels within one range interval of its
// nearest is placed at the run's mean range, and a pixel with no other in its interval (a
// mismatch) is left out. Their own noisy ranges would scatter voxels - and heights - in
// front of and behind every surface.
void StereoInserter::State::SnapToRange() {
  for (int col = 0; col < sensors.stereo.width; ++col) {
    const std::vector<int>& idx = by_column[col];  // nearest first
    for (size_t first = 0; first < idx.size();) {
      const double far =
          model.RhoInterval(points.disparity_px[idx[first]], options.stereo_range_k).second;
      size_t last = first;
      while (last < idx.size() && fb() / points.disparity_px[idx[last]] <= far) ++last;
      SnapRun(col, first, last);
      first = last;
    }
  }
}

// One run [first, last) of a column's obstacle pixels. Only a surface that stands up is one
// range: a table top seen from above spreads over its depth for real, its range growing row
// by row. Upright: the depth change that a line fitted to range over row predicts across
// the run is less than the run's height.
void StereoInserter::State::SnapRun(int col, size_t first, size_t last) {
  const std::vector<int>& idx = by_column[col];
  const int n = static_cast<int>(last - first);
  if (n < options.stereo_min_support) {
    for (size_t k = first; k < last; ++k) insert[idx[k]] = kNo;
    return;
  }
  double sum_d = 0.0, sr = 0.0, srr = 0.0, sq = 0.0, srq = 0.0;
  float z_lo = 1e9f, z_hi = -1e9f;
  int row_lo = 1 << 30, row_hi = -1;
  for (size_t k = first; k < last; ++k) {
    const int i = idx[k];
    sum_d += points.disparity_px[i];
    z_lo = std::min(z_lo, points.cloud[i].z);
    z_hi = std::max(z_hi, points.cloud[i].z);
    const double r = points.row[i];
    const double q = fb() / points.disparity_px[i];
    sr += r;
    srr += r * r;
    sq += q;
    srq += r * q;
    row_lo = std::min(row_lo, static_cast<int>(r));
    row_hi = std::max(row_hi, static_cast<int>(r));
  }
  const double var_r = srr - sr * sr / n;
  const double slope = var_r > 1e-9 ? (srq - sr * sq / n) / var_r : 0.0;
  if (std::fabs(slope) * (row_hi - row_lo) > z_hi - z_lo) return;  // not upright
  const float mean_d = static_cast<float>(sum_d / n);
  // The run measures its range together: its interval shrinks as in ExtractColumns.
  const double k_run =
      options.stereo_range_k / std::sqrt(std::min(n, options.stereo_interval_pixels));
  const auto interval = model.RhoInterval(mean_d, k_run);
  const float near = static_cast<float>(interval.first);
  const bool tight = 0.5 * (interval.second - interval.first) <= options.octree_max_halfwidth_m;
  for (size_t k = first; k < last; ++k) {
    const int i = idx[k];
    near_m[i] = near;
    if (!tight) {
      insert[i] = kIfNew;
      far_m[i] = static_cast<float>(interval.second);
    }
    const Eigen::Vector3d p = model.Reproject(points.row[i], col, mean_d);
    points.cloud[i] = pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                    static_cast<float>(p.z()));
  }
}

// The frame's change to the tree, column by column: hits at the obstacle points' voxels,
// misses at the tree's voxels the lines of sight pass in front of their ranges, and the
// frame's view of each column its points fall in.
void StereoInserter::State::ComputeColumnUpdate(const Pose2& world_T_robot,
                                                const OccupancyMap& map) {
  const HeightOcTree& tree = map.octree();
  const ColumnLayout& layout = map.columns();
  stereo::RobotToWorld(points.cloud, world_T_robot, &world_cloud);
  update.Clear(WorldToCell(origin, options.grid.resolution_m), update_radius);
  // Whether the tree holds each column's wide surface already, by the surface's near end.
  known_near.assign(sensors.stereo.width, -1.0f);
  known.assign(sensors.stereo.width, 0);
  for (size_t i = 0; i < world_cloud.size(); ++i) {
    if (insert[i] == kNo) continue;
    const pcl::PointXYZ& p = world_cloud[i];
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(p.x, p.y, p.z, key)) continue;
    const int level = layout.LevelFromKey(key[2]);
    ColumnChange* column = level >= 0 ? &update.At(KeyCell(key)) : nullptr;
    if (column != nullptr) {
      column->top_level = std::max(column->top_level, std::min(level, layout.levels() - 1));
      column->below_plane |= level == layout.below_plane();
      column->above_plane |= level == layout.above_plane();
    }
    if (insert[i] == kIfNew) {
      const int col = points.column[i];
      if (near_m[i] != known_near[col]) {
        known_near[col] = near_m[i];
        known[col] = SurfaceInTree(col, near_m[i], far_m[i], map);
      }
      if (known[col]) continue;
    }
    if (column != nullptr && level < layout.levels()) {
      column->hits |= uint64_t{1} << level;
    } else {
      update.other_hits.push_back(key);
    }
  }
  std::sort(update.other_hits.begin(), update.other_hits.end(), KeyLess);
  update.other_hits.erase(std::unique(update.other_hits.begin(), update.other_hits.end()),
                          update.other_hits.end());
  LookThrough(map);
}

// Whether the tree holds an occupied voxel on column col's ray within [near, far].
bool StereoInserter::State::SurfaceInTree(int col, double near, double far,
                                          const OccupancyMap& map) const {
  const double res = options.grid.resolution_m;
  for (GridRayIterator it(origin, dirs[col], far, res, near - res); !it.done(); it.Next()) {
    if (it.t_exit() < near) continue;
    if (map.column_cell(it.cell()).column_occupied != 0) return true;
  }
  return false;
}

// Eq. (3) in 3D: a pixel's line of sight runs from the camera (height H) to its point; the
// voxels of the columns it crosses at the heights it passes, in front of the near end of the
// pixel's range interval (less one voxel), are seen free (not by mismatches below the floor). Only
// voxels the tree holds are looked up (CellColumn::column_present), along each column's central
// ray.
void StereoInserter::State::LookThrough(const OccupancyMap& map) {
  GatherSights();
  const ColumnLayout& layout = map.columns();
  const double res = options.grid.resolution_m;
  band_low.resize(64);
  for (int l = 0; l < 64; ++l) band_low[l] = layout.LevelZ(l) - 0.5 * res - sensors.stereo.mount.z;
  for (int col = 0; col < sensors.stereo.width; ++col) LookAlong(col, map);
}

// Each column's lines of sight.
void StereoInserter::State::GatherSights() {
  const double H = sensors.stereo.mount.z;
  const double res = options.grid.resolution_m;
  for (auto& v : sights) v.clear();
  sights.resize(sensors.stereo.width);
  // The points came row by row, so the slopes fall: taken last first, each column's lines
  // are in order (LookAlong sorts them only if a model's rows are not).
  for (size_t i = points.cloud.size(); i-- > 0;) {
    // A pixel whose disparity puts its point below the floor is a mismatch: what it saw is
    // nearer than its range, so its line of sight shows nothing free.
    if (kinds[i] == stereo::PixelKind::kBelowFloor) continue;
    const double rho =
        HorizontalRange(points.cloud[i], sensors.stereo.mount.x, sensors.stereo.mount.y);
    const double reach = std::min<double>(near_m[i], options.stereo_max_range_m) - res;
    if (reach <= 0.0) continue;
    double clear = reach;
    if (kinds[i] == stereo::PixelKind::kFloor) {
      const double down = model.RowSlope(points.row[i]);
      if (down < 0.0) clear = std::min(H / -down, options.stereo_max_range_m);
    }
    sights[points.column[i]].push_back({static_cast<float>((points.cloud[i].z - H) / rho),
                                        static_cast<float>(reach), static_cast<float>(clear),
                                        static_cast<float>(rho - res)});
  }
}

// One column's central ray, out to its farthest line's reach: the misses at every cell the
// tree holds voxels in.
void StereoInserter::State::LookAlong(int col, const OccupancyMap& map) {
  std::vector<Sight>& sight = sights[col];
  if (sight.empty()) return;
  auto by_slope = [](const Sight& x, const Sight& y) { return x.slope < y.slope; };
  if (!std::is_sorted(sight.begin(), sight.end(), by_slope)) {
    std::sort(sight.begin(), sight.end(), by_slope);
  }
  size_t n = sight.size();
  live_slope.resize(n + kLinePad);  // the padding is written by DropEndedLines, at the first cell
  live_reach.resize(n);
  float far = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    far = std::max(far, sight[i].reach);
    live_slope[i] = sight[i].slope;
    live_reach[i] = sight[i].reach;
  }
  float next_end = 0.0f;
  const double res = options.grid.resolution_m;
  // The cells the tree holds voxels in first, then their levels: the walk alone is a tight
  // loop, and nine cells in ten hold none.
  held.clear();
  for (GridRayIterator it(origin, dirs[col], far, res); !it.done(); it.Next()) {
    const uint64_t present = map.column_cell(it.cell()).column_present;
    if (present != 0) held.push_back({it.cell(), it.t_enter(), it.t_exit(), present});
  }
  for (const HeldCell& h : held) {
    const uint64_t present = h.present;
    const double t0 = std::max(h.t_enter, 1e-6), t1 = h.t_exit;
    if (next_end < t1) {
      n = DropEndedLines(t1, n, &next_end);
      if (n == 0) return;
    }
    // The levels of `present` whose voxel a live line passes within the cell's [t0, t1]. The
    // slopes whose lines pass a voxel's height band [a, b] (relative to the camera) there lie
    // in [lo(a), hi(b)]. Both bounds grow with the level, so each level's search starts where
    // the one below it ended, and the levels whose band every line passes above are left out
    // at once.
    const double inv0 = 1.0 / t0, inv1 = 1.0 / t1;
    auto slope_to = [&](double z) { return static_cast<float>(std::max(z * inv0, z * inv1)); };
    size_t first = 0;
    uint64_t misses = 0;
    const int lowest = LowestLevelReached(live_slope[0], t0, t1, slope_to);
    const uint64_t reached = lowest >= 64 ? 0 : ~uint64_t{0} << lowest;
    for (uint64_t levels = present & reached; levels != 0; levels &= levels - 1) {
      const int l = __builtin_ctzll(levels);
      const double a = band_low[l], b = a + res;
      const float lo = static_cast<float>(std::min(a * inv0, a * inv1));
      const float hi = slope_to(b);
      // The lines below the band, kLinePad at a time: as the slopes are sorted, the count of
      // those below lo among the next kLinePad is the step (the loop's exit is then taken
      // almost always at once, where one comparison per line would mispredict it).
      for (size_t step = kLinePad; step == kLinePad; first += step) {
        step = 0;
        for (size_t k = 0; k < kLinePad; ++k) step += live_slope[first + k] < lo ? 1 : 0;
      }
      if (first >= n) break;  // every line passes below the higher levels
      misses |= static_cast<uint64_t>(live_slope[first] <= hi) << l;
    }
    if (misses != 0) update.At(h.cell).misses |= misses;
  }
}

// Of the first n lines, those still reaching past t1, kept in order (slope, reach): how
// many, and *next_end the nearest of their reaches. Without a branch per line: which lines
// end at a cell depends on the data, and the mispredicted branches cost more than copying
// every line.
size_t StereoInserter::State::DropEndedLines(double t1, size_t n, float* next_end) {
  size_t kept = 0;
  for (size_t i = 0; i < n; ++i) {
    live_slope[kept] = live_slope[i];
    live_reach[kept] = live_reach[i];
    kept += live_reach[i] >= t1 ? 1 : 0;
  }
  if (kept == 0) return 0;
  std::fill(live_slope.begin() + static_cast<long>(kept),
            live_slope.begin() + static_cast<long>(kept + kLinePad), kAboveAll);
  *next_end = *std::min_element(live_reach.begin(), live_reach.begin() + static_cast<long>(kept));
  return kept;
}

// What each column says, as spans: free before R_min, occupied over [R_min, R_max] when R is
// within the obstacle range.
void StereoInserter::State::BuildSpans(const OccupancyMap& map, MapCounters* counters) {
  const double res = options.grid.resolution_m;
  spans.assign(sensors.stereo.width, Span{});
  for (int col = 0; col < sensors.stereo.width; ++col) {
    const StereoColumn& column = columns[col];
    Span& span = spans[col];
    if (column.has_obstacle) {
      // Like costmap_2d's obstacle_range and raytrace_range: an obstacle is marked only when
      // near enough for its range interval to be tight; one farther away, up to the mapping
      // range, still says the space before it is free.
      span.measured = true;
      span.free_end = std::min(column.range_min_m, options.stereo_max_range_m);
      span.occ_start = span.occ_end = span.free_end;
      span.range = column.range_m;
      span.same_surface = column.range_max_m - column.range_min_m;
      if (column.range_m > options.stereo_obstacle_range_m) continue;
      span.occupied = true;
      span.occ_end = column.range_max_m;
      if (options.lrf_resolves_stereo_range && column.height_m <= sensors.lrf.mount.z + res &&
          TakeLrfRange(col, map, &span)) {
        ++counters->stereo_ranges_from_lrf;
      }
    } else if (column.has_floor && options.floor_free_evidence) {
      // Beyond the paper: with floor points only, free space reaches the farthest of them.
      span.measured = true;
      span.free_end = span.occ_start = span.occ_end = span.range = column.floor_far_m;
    }
  }
}

// Beyond the paper (option lrf_resolves_stereo_range): the stereo saw this obstacle down
// to the LRF's scan height, and the LRF layer has an obstacle inside its range interval:
// the same surface, whose range the LRF knows to a few centimetres. The stereo's detection
// is put there instead of over its whole interval.
bool StereoInserter::State::TakeLrfRange(int col, const OccupancyMap& map, Span* span) {
  const double res = options.grid.resolution_m;
  const StereoColumn& column = columns[col];
  for (GridRayIterator it(origin, dirs[col], column.range_max_m, res, column.range_min_m - res);
       !it.done(); it.Next()) {
    if (it.t_exit() < column.range_min_m) continue;
    if (map.LrfClass(it.cell()) != CellClass::kObstacle) continue;
    span->free_end = span->occ_start = std::max(span->free_end, it.t_enter() - res);
    span->occ_end = std::min(span->occ_end, it.t_exit() + res);
    span->range = it.t_mid();
    return true;
  }
  return false;
}

void StereoInserter::State::CastColumns(const OccupancyMap& map, MapCounters* counters) {
  scratch.Reset(WorldToCell(origin, options.grid.resolution_m), scratch_radius);
  for (int col = 0; col < sensors.stereo.width; ++col) {
    CastColumn(col, map, counters);
  }
}

// One column's wedge into the scratch: no measurement where nothing was measured, not-O
// before its free end unless the visibility check keeps an old obstacle, O in its interval.
void StereoInserter::State::CastColumn(int col, const OccupancyMap& map, MapCounters* counters) {
  CountUnmeasured(col);
  if (!spans[col].measured) return;
  if (options.stereo_free_sight_height_m > 0.0) CoverColumn(col, spans[col].free_end);
  MarkWedge(col, map, counters);
}

// Nothing measured beyond the floor evidence (a textureless object, perhaps), or no range
// measurement at all in this direction: the counts grow - the latter only if the options
// say so (stereo_count_uncovered; off, a column the matcher matched nothing of is a
// failure in that direction, as a blank frame is one everywhere: a table top seen
// edge-on before a plain wall, which the LRF's word would free).
void StereoInserter::State::CountUnmeasured(int col) {
  const Span& span = spans[col];
  const bool counts = span.measured ? !columns[col].has_obstacle : options.stereo_count_uncovered;
  if (!counts) return;
  const double from = span.measured ? span.free_end : 0.0;
  const double to = std::min<double>(options.no_return_range_m, mover_near[col]);
  auto count_reach = [&](const Span&) { return to; };
  ForEachColumnWedgeCell(col, Span{}, count_reach, [&](const CellIndex& c, double t, const Span&) {
    if (t > from) scratch.Mark(c, kNoMeasurement);
  });
}

// The cells of the column's wedge, with what the span (blended with its neighbours' at the
// wedge's sides) says at each.
void StereoInserter::State::GatherWedge(int col) {
  ray_cells.clear();
  ForEachColumnWedgeCell(col, spans[col], FreeReach,
                         [&](const CellIndex& c, double t, const Span& s) {
                           ray_cells.push_back({c, t, s.free_end, s.occupied && t >= s.occ_start});
                         });
}

// The wedge's events: not-O before the free end (left out where the visibility check keeps
// an old obstacle, or the lines of sight do not cover the heights; weakened where they pass
// farther apart than a thin obstacle), O in the occupied interval.
void StereoInserter::State::MarkWedge(int col, const OccupancyMap& map, MapCounters* counters) {
  const double res = options.grid.resolution_m;
  const Span& span = spans[col];
  // Beyond the paper (option stereo_interval_ref_m): a detection spread over a wide interval
  // says less about each of its cells.
  int occupied_level = BayesUpdater::kLevels;
  if (options.stereo_interval_ref_m > 0.0 && span.occupied) {
    const double share = options.stereo_interval_ref_m / (span.occ_end - span.free_end);
    occupied_level = std::clamp(static_cast<int>(std::lround(share * BayesUpdater::kLevels)), 1,
                                BayesUpdater::kLevels);
  }
  const VisibilityCheck check(options, sensors.stereo.mount.z, span.range, columns[col].height_m,
                              res, map.stereo_bayes());
  const bool by_ray = options.visibility == VisibilityMode::kRay;
  bool skip_free = false;
  if (by_ray) {  // the whole ray is looked at before any of it is marked
    GatherWedge(col);
    skip_free = SkipRay(col, map);
    if (skip_free) ++counters->stereo_rays_skipped;
  }
  const bool covering = options.stereo_free_sight_height_m > 0.0;
  auto mark = [&](const CellIndex& cell, double t, double free_end, bool occupied) {
    if (t >= free_end) {
      if (occupied) scratch.Mark(cell, kOccupiedEvent, occupied_level);
      return;
    }
    const bool keep = skip_free || (options.visibility == VisibilityMode::kCell &&
                                    check.KeepsOldObstacle(map, cell, t));
    if (keep) {
      ++counters->stereo_cells_skipped;
      return;
    }
    const size_t k = static_cast<size_t>(t / res);
    if (covering && (k >= cover_level.size() || cover_level[k] == 0)) {
      // Not every height seen: not shown free, and counted as observed only if the
      // options say so (stereo_count_uncovered): counted, the paper's "undecided with
      // observation" takes the LRF's word for what the unseen heights may hold (a table
      // top the matcher lost: the LRF sees its legs only).
      if (options.stereo_count_uncovered) scratch.Mark(cell, kNoMeasurement);
      return;
    }
    scratch.Mark(cell, kFreeEvent, covering ? cover_level[k] : BayesUpdater::kLevels);
  };
  if (by_ray) {
    for (const RayCell& rc : ray_cells) mark(rc.cell, rc.t, rc.free_end, rc.occupied);
    return;
  }
  ForEachColumnWedgeCell(col, span, FreeReach, [&](const CellIndex& c, double t, const Span& s) {
    mark(c, t, s.free_end, s.occupied && t >= s.occ_start);
  });
}

// Beyond the paper (option stereo_free_sight_height_m): a line of sight shows free only the
// heights it passes. A column shows a cell free only where its lines of sight, at the cell's
// distance, pass through every height from that one up to the robot's, neighbouring lines
// no more than stereo_free_sight_gap_rows rows apart (2.5: a row missing is bridged, two
// are not; 8: up to seven): below the lowest line, or in a gap, an obstacle may be unseen - a low
// box the camera looks over once it is near, a table top it did not match, a plain cabinet. A line
// is clear up to the near end of its range interval (a floor pixel's up to where its row
// meets the floor), and up to the column's free end if its point is beyond it. cover_level[k]:
// for the cells at distance [k res, (k + 1) res), the strength of their free event by the
// widest height gap between neighbouring lines there (FreeLevel), or 0 where they are not
// covered.
void StereoInserter::State::CoverColumn(int col, double free_end) {
  const double res = options.grid.resolution_m;
  const double H = sensors.stereo.mount.z;
  const double low = options.stereo_free_sight_height_m;
  const double top = sensors.robot.height_m;
  const double gap_per_m = options.stereo_free_sight_gap_rows / sensors.stereo.focal_px;
  cover_level.assign(static_cast<size_t>(std::ceil(free_end / res)) + 1, 0);
  lines.clear();  // (slope, clear to), by slope
  for (const Sight& s : sights[col]) {
    lines.push_back({s.slope, std::max(s.clear, std::min(s.beyond, static_cast<float>(free_end)))});
  }
  if (lines.empty() || lines[0].first >= 0.0) return;
  // Nearer than where the lowest line of all comes down to `low`, nothing is covered.
  const size_t first = static_cast<size_t>(std::max(0.0, (H - low) / -lines[0].first / res - 0.5));
  // The climb from the lowest line clear at the distance; the lines not clear at the front
  // are not clear farther either, so the front only moves on.
  size_t front = 0;
  for (size_t k = first; k < cover_level.size(); ++k) {
    const double t = (k + 0.5) * res;
    while (front < lines.size() && lines[front].second < t) ++front;
    if (front == lines.size()) return;  // no line reaches this far
    double reached = H + lines[front].first * t;
    if (reached > low) continue;  // the lowest line passes above `low`
    const double gap = gap_per_m * t;
    double widest = 0.0;
    for (size_t i = front; reached < top;) {
      if (++i == lines.size()) break;
      if (lines[i].second < t) continue;
      const double h = H + lines[i].first * t;
      if (h - reached > gap) break;
      widest = std::max(widest, h - reached);
      reached = h;
    }
    if (reached >= top) {
      cover_level[k] = static_cast<uint8_t>(FreeLevel(static_cast<float>(widest)));
    }
  }
}

// Beyond the paper (option stereo_thin_obstacle_m): an obstacle thinner than the gap between
// two neighbouring lines of sight (a seat, a shelf board seen from afar) lies between them
// unseen unless it happens to meet one: of a gap g only thin / g of its heights show it. A
// free event where the lines are that far apart is weakened to that share, so that the few
// views which meet the seat outweigh the many which pass over and under it.
int StereoInserter::State::FreeLevel(double gap) const {
  const double thin = options.stereo_thin_obstacle_m;
  if (thin <= 0.0 || gap <= thin) return BayesUpdater::kLevels;
  return std::max(1, static_cast<int>(std::lround(thin / gap * BayesUpdater::kLevels)));
}

// Visibility `ray`: the whole ray's free update is left out when the old obstacles in
// front of the new one are all below its line of sight. Old obstacles closer to R than one
// pixel's range uncertainty may be this obstacle itself, blurred by earlier views: not
// obstacles in front of it.
bool StereoInserter::State::SkipRay(int col, const OccupancyMap& map) const {
  const StereoColumn& column = columns[col];
  const Span& span = spans[col];
  const VisibilityCheck check(options, sensors.stereo.mount.z, span.range, column.height_m,
                              options.grid.resolution_m, map.stereo_bayes());
  const double blur =
      column.has_obstacle
          ? column.range_m -
                model.RhoInterval(model.DisparityFromRho(column.range_m), options.stereo_range_k)
                    .first
          : 0.0;
  bool any = false;
  for (const RayCell& rc : ray_cells) {
    if (rc.t >= std::min(rc.free_end, span.range - blur)) continue;
    if (!check.IsOldObstacle(map, rc.cell)) continue;
    const HeightStats& height = map.heights(rc.cell);
    if (check.BelowLineOfSight(height, rc.t)) {
      any = true;
    } else if (height.n >= options.visibility_conflict_heights) {
      // Only an obstacle measured often enough overrules the others: a few heights may be
      // the blur of an obstacle behind.
      return false;
    }
  }
  return any;
}

}  // namespace omninav::mapping
