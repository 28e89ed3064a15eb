#include "omninav/sim/world.h"

#include <cmath>

namespace omninav::sim {

std::vector<Eigen::Vector2d> BoxCorners(const WorldObject& box) {
  const double c = std::cos(box.yaw_rad);
  const double s = std::sin(box.yaw_rad);
  const Eigen::Vector2d ax(c, s);
  const Eigen::Vector2d ay(-s, c);
  const Eigen::Vector2d hx = 0.5 * box.size.x() * ax;
  const Eigen::Vector2d hy = 0.5 * box.size.y() * ay;
  return {box.center - hx - hy, box.center + hx - hy, box.center + hx + hy, box.center - hx + hy};
}

bool FloorRegion::Contains(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = p - center;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return std::fabs(c * d.x() + s * d.y()) <= 0.5 * size.x() &&
         std::fabs(-s * d.x() + c * d.y()) <= 0.5 * size.y();
}

void World::Bounds(Eigen::Vector2d* min_xy, Eigen::Vector2d* max_xy) const {
  Eigen::Vector2d lo(start.x, start.y);
  Eigen::Vector2d hi = lo;
  auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const WorldObject& o : objects) {
    if (o.type == WorldObject::Type::kBox) {
      for (const auto& corner : BoxCorners(o)) grow(corner);
    } else {
      grow(o.center - Eigen::Vector2d::Constant(o.radius_m));
      grow(o.center + Eigen::Vector2d::Constant(o.radius_m));
    }
  }
  for (const auto& p : path) grow(p);
  if (goal) grow(*goal);
  *min_xy = lo;
  *max_xy = hi;
}

}  // namespace omninav::sim
