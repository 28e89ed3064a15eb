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

Eigen::Vector2d Walker::At(double t) const {
  // The walk as one cycle of legs: the waypoints in order, then back (or round to the
  // first), with a pause at each end of the path.
  std::vector<Eigen::Vector2d> points = path;
  if (loop) {
    points.push_back(path.front());
  } else {
    points.insert(points.end(), path.rbegin() + 1, path.rend());
  }
  std::vector<double> leg_start(points.size(), 0.0);               // time at which each leg begins
  const size_t turn = loop ? points.size() - 1 : path.size() - 1;  // where the first pause is
  double cycle = 0.0;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    if (i == turn) cycle += pause_s;
    leg_start[i] = cycle;
    cycle += (points[i + 1] - points[i]).norm() / speed_mps;
  }
  cycle += pause_s;  // at the start again
  double tau = t - start_s;
  if (tau <= 0.0 || cycle <= 0.0) return path.front();
  tau = std::fmod(tau, cycle);
  for (size_t i = points.size() - 1; i-- > 0;) {
    if (tau < leg_start[i]) continue;
    const double length = (points[i + 1] - points[i]).norm();
    const double s = std::min((tau - leg_start[i]) * speed_mps, length);
    return length > 0.0 ? points[i] + (points[i + 1] - points[i]) * (s / length) : points[i];
  }
  return path.front();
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
  for (const Walker& w : walkers) {
    for (const auto& p : w.path) {
      grow(p - Eigen::Vector2d::Constant(w.radius_m));
      grow(p + Eigen::Vector2d::Constant(w.radius_m));
    }
  }
  if (goal) grow(*goal);
  *min_xy = lo;
  *max_xy = hi;
}

}  // namespace omninav::sim
