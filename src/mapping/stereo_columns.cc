#include "omninav/mapping/stereo_columns.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "omninav/stereo/disparity_cloud.h"

namespace omninav::mapping {

namespace {

struct ColumnPoint {
  float rho;
  float z;
  float disparity;
  int index;  // in the frame's points
};
// Obstacle points per column as (rho, z, disparity), sorted by rho.
using PointsByColumn = std::vector<std::vector<ColumnPoint>>;

// A column's points nearest first: by disparity, largest first (so by rho), then as they
// came (by index). Sorted as keys (a positive float's bits order as the float does; the
// position below them), then gathered.
void SortNearestFirst(std::vector<ColumnPoint>* pts) {
  static thread_local std::vector<uint64_t> keys;
  static thread_local std::vector<ColumnPoint> sorted;
  keys.resize(pts->size());
  for (size_t i = 0; i < pts->size(); ++i) {
    uint32_t bits;
    std::memcpy(&bits, &(*pts)[i].disparity, sizeof(bits));
    keys[i] = (static_cast<uint64_t>(~bits) << 32) | i;
  }
  std::sort(keys.begin(), keys.end());
  sorted.resize(pts->size());
  for (size_t i = 0; i < keys.size(); ++i) sorted[i] = (*pts)[keys[i] & 0xffffffffu];
  pts->swap(sorted);
}

// The first pass: every pixel classified; floor pixels extend their column's floor, obstacle
// points below the robot's height are gathered per column.
void GatherPoints(const stereo::StereoPoints& points, const stereo::OmniStereoModel& model,
                  const ColumnOptions& options, std::vector<StereoColumn>* columns,
                  std::vector<stereo::PixelKind>* kinds, PointsByColumn* per_column) {
  for (size_t i = 0; i < points.cloud.size(); ++i) {
    const int col = points.column[i];
    StereoColumn& out = (*columns)[col];
    out.any_match = true;
    const double d = points.disparity_px[i];
    const double rho = model.RhoFromDisparity(d);
    const double z = points.cloud[i].z;
    const stereo::PixelKind kind = stereo::ClassifyPixel(model, points.row[i], d, options.floor_k);
    if (kinds) (*kinds)[i] = kind;
    if (kind == stereo::PixelKind::kBelowFloor) continue;  // a mismatch
    if (kind == stereo::PixelKind::kFloor || z <= options.floor_margin_m) {
      if (rho > options.max_range_m) continue;
      // Where a floor pixel lies follows from its row alone: the floor seen through the
      // near edge of the pixel, half a row lower, is at H / -slope. (Its noisy disparity
      // only told it is floor; the farthest of many noisy ranges would overshoot.)
      const double slope = (model.config().v0_px - (points.row[i] + 0.5)) / model.config().focal_px;
      if (slope >= 0.0) continue;
      out.has_floor = true;
      out.floor_far_m = std::max(out.floor_far_m, model.config().mount.z / -slope);
    } else if (z < options.robot_height_m) {
      (*per_column)[col].push_back({static_cast<float>(rho), static_cast<float>(z),
                                    static_cast<float>(d), static_cast<int>(i)});
    }
  }
  for (auto& pts : *per_column) SortNearestFirst(&pts);
}

// The points of a column with rho within [lo, hi] (sorted by rho).
std::pair<std::vector<ColumnPoint>::const_iterator, std::vector<ColumnPoint>::const_iterator>
PointsIn(const std::vector<ColumnPoint>& pts, double lo, double hi) {
  auto first = std::lower_bound(pts.begin(), pts.end(), lo,
                                [](const ColumnPoint& p, double v) { return p.rho < v; });
  auto last = first;
  while (last != pts.end() && last->rho <= hi) ++last;
  return {first, last};
}

// Obstacle points of a column and its two neighbours within [lo, hi]. Counting the
// neighbours keeps thin horizontal edges (a table top seen by a single row from afar spans
// many columns) while a mismatch, which is alone, still finds no support.
int SupportIn(const PointsByColumn& per_column, int col, double lo, double hi) {
  const int width = static_cast<int>(per_column.size());
  int support = 0;
  for (int dc = -1; dc <= 1; ++dc) {
    const auto [first, last] = PointsIn(per_column[(col + dc + width) % width], lo, hi);
    support += static_cast<int>(last - first);
  }
  return support;
}

// The lowest of a column's points within [lo, hi] (1e9 if none).
double LowestIn(const std::vector<ColumnPoint>& pts, double lo, double hi) {
  double lowest = 1e9;
  const auto [first, last] = PointsIn(pts, lo, hi);
  for (auto it = first; it != last; ++it) lowest = std::min(lowest, static_cast<double>(it->z));
  return lowest;
}

// The second pass, for one column: its nearest supported surface (range R, its interval
// and h, the lowest point seen at R or beyond within it).
void ResolveColumn(const PointsByColumn& per_column, int col, const stereo::OmniStereoModel& model,
                   const ColumnOptions& options, StereoColumn* out) {
  const std::vector<ColumnPoint>& pts = per_column[col];
  for (const ColumnPoint& p : pts) {
    const auto [lo, hi] = model.RhoInterval(p.disparity, options.range_k);
    if (SupportIn(per_column, col, lo, hi) < options.min_support) continue;
    const double lowest = LowestIn(pts, p.rho, hi);
    // Beyond the paper: the column's own pixels on this surface measure its range
    // independently, so R is their mean disparity's range and the interval shrinks with
    // their number (capped: neighbouring pixels' matching errors are not independent).
    double sum_d = 0.0;
    int n = 0;
    for (auto [q, end] = PointsIn(pts, lo, hi); q != end; ++q, ++n) sum_d += q->disparity;
    const double mean_d = sum_d / n;
    const double k = options.range_k / std::sqrt(std::min(n, options.interval_pixels_max));
    const auto [r_lo, r_hi] = model.RhoInterval(mean_d, k);
    out->has_obstacle = true;
    out->range_m = model.RhoFromDisparity(mean_d);
    // Free space ends before the nearest supported point too: on a surface seen at a slant
    // (a box top from above) the mean lies inside the object.
    out->range_min_m = std::min(r_lo, static_cast<double>(p.rho));
    out->range_max_m = r_hi;
    out->height_m = lowest;
    return;
  }
}

}  // namespace

void ExtractColumns(const stereo::StereoPoints& points, const stereo::OmniStereoModel& model,
                    const ColumnOptions& options, std::vector<StereoColumn>* columns,
                    std::vector<stereo::PixelKind>* kinds,
                    std::vector<std::vector<int>>* nearest_first) {
  const int width = model.config().width;
  if (kinds) kinds->assign(points.cloud.size(), stereo::PixelKind::kFloor);
  columns->assign(width, StereoColumn{});
  static thread_local PointsByColumn per_column;
  per_column.resize(width);
  for (auto& v : per_column) v.clear();
  GatherPoints(points, model, options, columns, kinds, &per_column);
  for (int col = 0; col < width; ++col) {
    ResolveColumn(per_column, col, model, options, &(*columns)[col]);
  }
  if (nearest_first == nullptr) return;
  nearest_first->resize(width);
  for (int col = 0; col < width; ++col) {
    std::vector<int>& out = (*nearest_first)[col];
    out.clear();
    for (const ColumnPoint& p : per_column[col]) out.push_back(p.index);
  }
}

}  // namespace omninav::mapping
