#include "omninav/mapping/stereo_columns.h"

#include <algorithm>
#include <cmath>

#include "omninav/stereo/disparity_cloud.h"

namespace omninav::mapping {

void ExtractColumns(const stereo::StereoPoints& points, const stereo::OmniStereoModel& model,
                    const ColumnOptions& options, std::vector<StereoColumn>* columns,
                    std::vector<uint8_t>* kinds) {
  const int width = model.config().width;
  if (kinds) kinds->assign(points.cloud.size(), 0);
  columns->assign(width, StereoColumn{});
  // Obstacle points per column as (rho, z), gathered first, then resolved per column.
  struct Point {
    float rho;
    float z;
    float disparity;
  };
  static thread_local std::vector<std::vector<Point>> per_column;
  per_column.resize(width);
  for (auto& v : per_column) v.clear();

  for (size_t i = 0; i < points.cloud.size(); ++i) {
    const int col = points.column[i];
    StereoColumn& out = (*columns)[col];
    out.any_match = true;
    const double d = points.disparity_px[i];
    const double rho = model.RhoFromDisparity(d);
    const double z = points.cloud[i].z;
    const stereo::PixelKind kind = stereo::ClassifyPixel(model, points.row[i], d, options.floor_k);
    if (kinds) (*kinds)[i] = static_cast<uint8_t>(kind);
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
      per_column[col].push_back(
          {static_cast<float>(rho), static_cast<float>(z), static_cast<float>(d)});
    }
  }

  for (auto& pts : per_column) {
    std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.rho < b.rho; });
  }
  // Obstacle points of a column and its two neighbours within [lo, hi], and the lowest of
  // those in the column itself. Counting the neighbours keeps thin horizontal edges (a
  // table top seen by a single row from afar spans many columns) while a mismatch, which
  // is alone, still finds no support.
  auto support_in = [&](int col, double lo, double hi, double* lowest) {
    int support = 0;
    for (int dc = -1; dc <= 1; ++dc) {
      const std::vector<Point>& pts = per_column[(col + dc + width) % width];
      auto it = std::lower_bound(pts.begin(), pts.end(), lo,
                                 [](const Point& p, double v) { return p.rho < v; });
      for (; it != pts.end() && it->rho <= hi; ++it) {
        ++support;
        if (dc == 0) *lowest = std::min(*lowest, static_cast<double>(it->z));
      }
    }
    return support;
  };
  for (int col = 0; col < width; ++col) {
    const std::vector<Point>& pts = per_column[col];
    StereoColumn& out = (*columns)[col];
    for (const Point& p : pts) {
      const auto [lo, hi] = model.RhoInterval(p.disparity, options.range_k);
      double lowest = 1e9;
      if (support_in(col, lo, hi, &lowest) < options.min_support) continue;
      // h is the lowest point seen at R or beyond, within the interval.
      lowest = 1e9;
      support_in(col, p.rho, hi, &lowest);
      // Beyond the paper: the column's own pixels on this surface measure its range
      // independently, so R is their mean disparity's range and the interval shrinks with
      // their number (capped: neighbouring pixels' matching errors are not independent).
      double sum_d = 0.0;
      int n = 0;
      for (const Point& q : pts) {
        if (q.rho < lo) continue;
        if (q.rho > hi) break;
        sum_d += q.disparity;
        ++n;
      }
      const double mean_d = sum_d / n;
      const double k = options.range_k / std::sqrt(std::min(n, options.interval_pixels_max));
      const auto [r_lo, r_hi] = model.RhoInterval(mean_d, k);
      out.has_obstacle = true;
      out.range_m = model.RhoFromDisparity(mean_d);
      // Free space ends before the nearest supported point too: on a surface seen at a
      // slant (a box top from above) the mean lies inside the object.
      out.range_min_m = std::min(r_lo, static_cast<double>(p.rho));
      out.range_max_m = r_hi;
      out.height_m = lowest;
      break;
    }
  }
}

}  // namespace omninav::mapping
