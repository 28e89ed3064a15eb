#include "object_accuracy.h"

#include <algorithm>
#include <cmath>

#include "omninav/sim/truth_map.h"
#include "printf.h"

namespace omninav::pipeline {
namespace {

void FootprintBounds(const sim::WorldObject& o, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  if (o.type == sim::WorldObject::Type::kCylinder) {
    *lo = o.center.array() - o.radius_m;
    *hi = o.center.array() + o.radius_m;
    return;
  }
  *lo = Eigen::Vector2d(1e300, 1e300);
  *hi = -*lo;
  for (const Eigen::Vector2d& p : sim::BoxCorners(o)) {
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  }
}

ObjectFreed CountCells(const sim::WorldObject& o, const mapping::MapBuilder& map, double res) {
  ObjectFreed f;
  Eigen::Vector2d lo, hi;
  FootprintBounds(o, &lo, &hi);
  const mapping::CellIndex a = mapping::WorldToCell(lo, res);
  const mapping::CellIndex b = mapping::WorldToCell(hi, res);
  for (int y = a.y; y <= b.y; ++y) {
    for (int x = a.x; x <= b.x; ++x) {
      const Eigen::Vector2d corner(x * res, y * res);
      if (!sim::FootprintOverlapsSquare(o, corner, corner + Eigen::Vector2d(res, res))) continue;
      const mapping::CellIndex c{x, y};
      if (!map.Observed(c)) continue;
      ++f.observed;
      f.free += map.Free(c);
    }
  }
  return f;
}

}  // namespace

std::vector<ObjectFreed> ObjectsFreed(const sim::World& world, const mapping::MapBuilder& map,
                                      double robot_height_m, double z_low_m) {
  const double res = map.options().grid.resolution_m;
  std::vector<ObjectFreed> freed;
  for (size_t i = 0; i < world.objects.size(); ++i) {
    const sim::WorldObject& o = world.objects[i];
    if (o.z_max_m < z_low_m || o.z_min_m > robot_height_m) continue;  // not in the truth map
    ObjectFreed f = CountCells(o, map, res);
    if (f.free == 0) continue;
    f.index = static_cast<int>(i);
    f.source_line = o.source_line;
    f.object = &o;
    freed.push_back(f);
  }
  std::stable_sort(freed.begin(), freed.end(),
                   [](const ObjectFreed& a, const ObjectFreed& b) { return a.free > b.free; });
  return freed;
}

std::string Describe(const ObjectFreed& f) {
  const sim::WorldObject& o = *f.object;
  const char* type = o.type == sim::WorldObject::Type::kCylinder ? "cylinder" : "box";
  return Printf("%s (%.2f, %.2f) z %.2f-%.2f, world line %d: %d of %d cells free", type,
                o.center.x(), o.center.y(), o.z_min_m, o.z_max_m, f.source_line, f.free,
                f.observed);
}

}  // namespace omninav::pipeline
