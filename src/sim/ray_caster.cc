#include "omninav/sim/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omninav::sim {
namespace {

// Slab test of a ray against an axis-aligned rectangle [-h, h] in the box frame.
bool BoxCrossing(const WorldObject& box, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                 double* t_in, double* t_out) {
  const double c = std::cos(box.yaw_rad);
  const double s = std::sin(box.yaw_rad);
  const Eigen::Vector2d d0 = origin - box.center;
  const double ox = c * d0.x() + s * d0.y();
  const double oy = -s * d0.x() + c * d0.y();
  const double dx = c * dir.x() + s * dir.y();
  const double dy = -s * dir.x() + c * dir.y();
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  const double o[2] = {ox, oy};
  const double d[2] = {dx, dy};
  const double h[2] = {0.5 * box.size.x(), 0.5 * box.size.y()};
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (o[k] < -h[k] || o[k] > h[k]) return false;
    } else {
      double a = (-h[k] - o[k]) / d[k];
      double b = (h[k] - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
  }
  if (hi < lo || hi < 0.0) return false;
  *t_in = std::max(lo, 0.0);
  *t_out = hi;
  return true;
}

bool CylinderCrossing(const WorldObject& cyl, const Eigen::Vector2d& origin,
                      const Eigen::Vector2d& dir, double* t_in, double* t_out) {
  const Eigen::Vector2d m = origin - cyl.center;
  const double b = m.dot(dir);
  const double c = m.squaredNorm() - cyl.radius_m * cyl.radius_m;
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  const double t0 = -b - sq;
  const double t1 = -b + sq;
  if (t1 < 0.0) return false;
  *t_in = std::max(t0, 0.0);
  *t_out = t1;
  return true;
}

}  // namespace

RayCaster::RayCaster(const World& world) : world_(world), first_walker_(world.objects.size()) {
  for (const Walker& w : world.walkers) {
    WorldObject o;
    o.type = WorldObject::Type::kCylinder;
    o.radius_m = w.radius_m;
    o.z_min_m = 0.0;
    o.z_max_m = w.height_m;
    o.source_line = w.source_line;
    world_.objects.push_back(o);
  }
  SetTime(0.0);
}

void RayCaster::SetTime(double t) {
  for (size_t k = 0; k < world_.walkers.size(); ++k) {
    world_.objects[first_walker_ + k].center = world_.walkers[k].At(t);
  }
}

void RayCaster::ColumnCrossings(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                                std::vector<Crossing>* crossings) const {
  crossings->clear();
  for (size_t i = 0; i < world_.objects.size(); ++i) {
    const WorldObject& o = world_.objects[i];
    Crossing c;
    c.object = static_cast<int>(i);
    const bool hit = o.type == WorldObject::Type::kBox
                         ? BoxCrossing(o, origin, dir, &c.t_in, &c.t_out)
                         : CylinderCrossing(o, origin, dir, &c.t_in, &c.t_out);
    if (hit) crossings->push_back(c);
  }
  std::sort(crossings->begin(), crossings->end(),
            [](const Crossing& a, const Crossing& b) { return a.t_in < b.t_in; });
}

std::optional<RayCaster::Hit> RayCaster::FirstHit(const std::vector<Crossing>& crossings, double z0,
                                                  double slope, double max_rho,
                                                  bool with_floor) const {
  double best = max_rho;
  std::optional<Hit> hit;
  if (with_floor && slope < 0.0) {
    const double t_floor = -z0 / slope;
    if (t_floor > 0.0 && t_floor <= best) {
      best = t_floor;
      hit = Hit{t_floor, 0.0, -1, true};
    }
  }
  for (const Crossing& c : crossings) {
    if (c.t_in > best) break;  // sorted: nothing later can be nearer
    const WorldObject& o = world_.objects[c.object];
    // Along-ray range where z0 + slope * t lies within [z_min, z_max].
    double lo = c.t_in;
    double hi = std::min(c.t_out, best);
    if (std::fabs(slope) < 1e-12) {
      if (z0 < o.z_min_m || z0 > o.z_max_m) continue;
    } else {
      double a = (o.z_min_m - z0) / slope;
      double b = (o.z_max_m - z0) / slope;
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
    if (lo <= hi && lo > 0.0 && lo < best) {
      best = lo;
      hit = Hit{lo, z0 + slope * lo, c.object, o.textured};
    }
  }
  return hit;
}

bool RayCaster::Occluded(const std::vector<Crossing>& crossings, double z0, double rho_end,
                         double z_end, double eps_m) const {
  const double end = rho_end - eps_m;
  if (end <= 0.0) return false;
  const double slope = (z_end - z0) / rho_end;
  for (const Crossing& c : crossings) {
    if (c.t_in >= end) break;
    const WorldObject& o = world_.objects[c.object];
    const double lo = std::max(c.t_in, 0.0);
    const double hi = std::min(c.t_out, end);
    if (hi < lo) continue;
    // z is linear on [lo, hi]: the segment meets [z_min, z_max] unless it stays above or
    // below it over the whole crossing.
    const double za = z0 + slope * lo;
    const double zb = z0 + slope * hi;
    if (std::max(za, zb) >= o.z_min_m && std::min(za, zb) <= o.z_max_m) return true;
  }
  return false;
}

std::optional<double> RayCaster::CastHorizontal(const Eigen::Vector2d& origin, double bearing_rad,
                                                double z_m, double max_range_m) const {
  std::vector<Crossing> crossings;
  ColumnCrossings(origin, {std::cos(bearing_rad), std::sin(bearing_rad)}, &crossings);
  const auto hit = FirstHit(crossings, z_m, 0.0, max_range_m, false);
  if (!hit) return std::nullopt;
  return hit->rho_m;
}

bool RayCaster::FloorTextured(const Eigen::Vector2d& p) const {
  for (const FloorRegion& r : world_.floor) {
    if (r.Contains(p)) return r.textured;
  }
  return true;
}

double RayCaster::DistanceToSurface(const Eigen::Vector3d& p) const {
  double best = std::fabs(p.z());  // the floor
  for (const WorldObject& o : world_.objects) {
    const double zc = 0.5 * (o.z_min_m + o.z_max_m);
    const double hz = 0.5 * (o.z_max_m - o.z_min_m);
    const double qz = std::fabs(p.z() - zc) - hz;
    double q[2];
    int n = 0;
    if (o.type == WorldObject::Type::kBox) {
      const double c = std::cos(o.yaw_rad);
      const double s = std::sin(o.yaw_rad);
      const Eigen::Vector2d d = p.head<2>() - o.center;
      q[0] = std::fabs(c * d.x() + s * d.y()) - 0.5 * o.size.x();
      q[1] = std::fabs(-s * d.x() + c * d.y()) - 0.5 * o.size.y();
      n = 2;
    } else {
      q[0] = (p.head<2>() - o.center).norm() - o.radius_m;
      n = 1;
    }
    // Signed distance to the prism: outside part plus (negative) inside part.
    double outside = std::max(qz, 0.0) * std::max(qz, 0.0);
    double inside = qz;
    for (int k = 0; k < n; ++k) {
      outside += std::max(q[k], 0.0) * std::max(q[k], 0.0);
      inside = std::max(inside, q[k]);
    }
    const double sd = std::sqrt(outside) + std::min(inside, 0.0);
    best = std::min(best, std::fabs(sd));
  }
  return best;
}

}  // namespace omninav::sim
