#include "omninav/mapping/map_evaluation.h"

#include <cmath>
#include <vector>

namespace omninav::mapping {

MapAccuracy EvaluateMap(const MapBuilder& map, const io::GrayMap& truth, const Trajectory& path,
                        double near_path_m) {
  const double res = truth.resolution_m;
  const int ox = static_cast<int>(std::lround(truth.origin_x_m / res));
  const int oy = static_cast<int>(std::lround(truth.origin_y_m / res));
  // Cells within near_path_m of the path, stamped disc by disc around samples 5 cm apart.
  std::vector<uint8_t> near(truth.data.size(), 0);
  const int r = static_cast<int>(std::ceil(near_path_m / res));
  Eigen::Vector2d last(1e300, 1e300);
  for (const StampedPose& sp : path.poses()) {
    const Eigen::Vector2d p = sp.pose.translation();
    if ((p - last).norm() < res) continue;
    last = p;
    const CellIndex c = WorldToCell(p, res);
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const int ix = c.x + dx - ox;
        const int iy = c.y + dy - oy;
        if (ix < 0 || iy < 0 || ix >= truth.width || iy >= truth.height) continue;
        const Eigen::Vector2d center = CellCenter({c.x + dx, c.y + dy}, res);
        if ((center - p).norm() <= near_path_m) {
          near[static_cast<size_t>(truth.height - 1 - iy) * truth.width + ix] = 1;
        }
      }
    }
  }
  // The free space a robot on the path could see: truth-free cells near the path that
  // connect to the path through truth-free cells (not the inside of a closed cabinet, not
  // the far side of a wall).
  auto index = [&](int ix, int iy) {
    return static_cast<size_t>(truth.height - 1 - iy) * truth.width + ix;
  };
  std::vector<uint8_t> reachable(truth.data.size(), 0);
  std::vector<std::pair<int, int>> stack;
  for (const StampedPose& sp : path.poses()) {
    const CellIndex c = WorldToCell(sp.pose.translation(), res);
    const int ix = c.x - ox;
    const int iy = c.y - oy;
    if (ix < 0 || iy < 0 || ix >= truth.width || iy >= truth.height) continue;
    const size_t i = index(ix, iy);
    if (!reachable[i] && near[i] && truth.data[i] != io::GrayMap::kOccupied) {
      reachable[i] = 1;
      stack.emplace_back(ix, iy);
    }
  }
  while (!stack.empty()) {
    const auto [ix, iy] = stack.back();
    stack.pop_back();
    const int nx[4] = {ix + 1, ix - 1, ix, ix};
    const int ny[4] = {iy, iy, iy + 1, iy - 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < 0 || ny[k] < 0 || nx[k] >= truth.width || ny[k] >= truth.height) continue;
      const size_t i = index(nx[k], ny[k]);
      if (reachable[i] || !near[i] || truth.data[i] == io::GrayMap::kOccupied) continue;
      reachable[i] = 1;
      stack.emplace_back(nx[k], ny[k]);
    }
  }
  MapAccuracy a;
  for (int iy = 0; iy < truth.height; ++iy) {
    for (int ix = 0; ix < truth.width; ++ix) {
      const CellIndex c{ox + ix, oy + iy};
      const bool occupied = truth.cell(ix, iy) == io::GrayMap::kOccupied;
      if (occupied) {
        if (!map.Observed(c)) continue;
        ++a.truth_occupied_observed;
        if (map.Free(c)) ++a.false_free;
      } else if (reachable[index(ix, iy)]) {
        ++a.truth_free_near_path;
        if (map.Free(c)) ++a.free_near_path;
      }
    }
  }
  return a;
}

}  // namespace omninav::mapping
