#include "omninav/sim/truth_map.h"

#include <algorithm>
#include <cmath>

namespace omninav::sim {
namespace {

// Separating-axis test on one axis.
bool Separated(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
               const Eigen::Vector2d& axis) {
  double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
  for (const auto& p : a) {
    amin = std::min(amin, p.dot(axis));
    amax = std::max(amax, p.dot(axis));
  }
  for (const auto& p : b) {
    bmin = std::min(bmin, p.dot(axis));
    bmax = std::max(bmax, p.dot(axis));
  }
  return amax <= bmin + 1e-9 || bmax <= amin + 1e-9;  // touching is not overlapping
}

}  // namespace

bool FootprintOverlapsSquare(const WorldObject& o, const Eigen::Vector2d& lo,
                             const Eigen::Vector2d& hi) {
  if (o.type == WorldObject::Type::kCylinder) {
    const Eigen::Vector2d nearest = o.center.cwiseMax(lo).cwiseMin(hi);
    return (nearest - o.center).norm() < o.radius_m;
  }
  const std::vector<Eigen::Vector2d> box = BoxCorners(o);
  const std::vector<Eigen::Vector2d> square = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  const double c = std::cos(o.yaw_rad);
  const double s = std::sin(o.yaw_rad);
  for (const Eigen::Vector2d& axis : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                      Eigen::Vector2d(c, s), Eigen::Vector2d(-s, c)}) {
    if (Separated(box, square, axis)) return false;
  }
  return true;
}

io::GrayMap RenderTruthOccupancy(const World& world, double robot_height_m, double resolution_m,
                                 double margin_m, double z_low_m) {
  Eigen::Vector2d lo, hi;
  world.Bounds(&lo, &hi);
  const double ox = std::floor((lo.x() - margin_m) / resolution_m) * resolution_m;
  const double oy = std::floor((lo.y() - margin_m) / resolution_m) * resolution_m;
  const int w = static_cast<int>(std::ceil((hi.x() + margin_m - ox) / resolution_m));
  const int h = static_cast<int>(std::ceil((hi.y() + margin_m - oy) / resolution_m));
  io::GrayMap map(w, h, resolution_m, ox, oy, io::GrayMap::kFree);
  for (const WorldObject& o : world.objects) {
    if (o.z_max_m < z_low_m || o.z_min_m > robot_height_m) continue;
    // Only the cells under the object's bounding box need the exact test.
    Eigen::Vector2d blo, bhi;
    World single;
    single.start = Pose2(o.center.x(), o.center.y(), 0.0);
    single.objects = {o};
    single.Bounds(&blo, &bhi);
    const int ix0 = std::max(0, static_cast<int>(std::floor((blo.x() - ox) / resolution_m)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((blo.y() - oy) / resolution_m)));
    const int ix1 = std::min(w - 1, static_cast<int>(std::floor((bhi.x() - ox) / resolution_m)));
    const int iy1 = std::min(h - 1, static_cast<int>(std::floor((bhi.y() - oy) / resolution_m)));
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const Eigen::Vector2d clo(ox + ix * resolution_m, oy + iy * resolution_m);
        const Eigen::Vector2d chi = clo + Eigen::Vector2d::Constant(resolution_m);
        if (FootprintOverlapsSquare(o, clo, chi)) map.cell(ix, iy) = io::GrayMap::kOccupied;
      }
    }
  }
  return map;
}

}  // namespace omninav::sim
