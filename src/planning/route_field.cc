#include "omninav/planning/route_field.h"

#include "omninav/planning/clearance_map.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace omninav::planning {
namespace {

constexpr float kUnreached = std::numeric_limits<float>::infinity();

struct Frontier {
  float cost;
  int cell;
  bool operator>(const Frontier& o) const { return cost > o.cost; }
};
using Queue = std::priority_queue<Frontier, std::vector<Frontier>, std::greater<Frontier>>;

// Per cell: 0 impassable, else the factor on its step length.
std::vector<float> StepFactors(const FreeSpaceGrid& g, const RouteCosts& costs) {
  std::vector<char> occupied(g.cells.size());
  for (size_t i = 0; i < g.cells.size(); ++i) occupied[i] = g.cells[i] == Space::kOccupied;
  const std::vector<float> to_occupied = ChamferDistance(occupied, g.width, g.height, false);
  std::vector<float> factor(g.cells.size(), 0.0f);
  for (size_t i = 0; i < g.cells.size(); ++i) {
    const double beyond = to_occupied[i] * g.resolution_m - costs.need_m;
    if (beyond < 0.0) continue;
    const double near =
        costs.near_band_m > 0.0 ? std::max(0.0, 1.0 - beyond / costs.near_band_m) : 0.0;
    const double kind = g.cells[i] == Space::kUnknown     ? costs.unknown_cost
                        : g.cells[i] == Space::kUndecided ? costs.undecided_cost
                                                          : 1.0;
    factor[i] = static_cast<float>(kind * (1.0 + costs.near_cost * near));
  }
  return factor;
}

// The goal's seeds, each at its straight distance to the goal: the goal's cell when it is
// inside the window - and, when the goal lies within an obstacle's footprint, the passable
// cells within `reach_m` of it, since the planner still has to come as near as it can - else
// every passable cell of the window's border.
void Seed(const FreeSpaceGrid& g, const Eigen::Vector2d& goal, const std::vector<float>& factor,
          double reach_m, std::vector<float>* cost, Queue* queue) {
  const auto seed = [&](int ix, int iy) {
    const int i = iy * g.width + ix;
    (*cost)[i] = std::min((*cost)[i], static_cast<float>((g.Center(ix, iy) - goal).norm()));
    queue->push({(*cost)[i], i});
  };
  const int gx = static_cast<int>(std::floor((goal.x() - g.origin.x()) / g.resolution_m));
  const int gy = static_cast<int>(std::floor((goal.y() - g.origin.y()) / g.resolution_m));
  const bool inside = gx >= 0 && gy >= 0 && gx < g.width && gy < g.height;
  if (inside) seed(gx, gy);
  if (inside && factor[gy * g.width + gx] > 0.0f) return;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (factor[iy * g.width + ix] == 0.0f) continue;
      const bool border = ix == 0 || iy == 0 || ix == g.width - 1 || iy == g.height - 1;
      if (inside ? (g.Center(ix, iy) - goal).norm() <= reach_m : border) seed(ix, iy);
    }
  }
}

}  // namespace

RouteField::RouteField(const FreeSpaceGrid& g, const Eigen::Vector2d& goal,
                       const RouteCosts& costs) {
  grid_.width = g.width;  // the geometry alone: the field is all it keeps of the window
  grid_.height = g.height;
  grid_.resolution_m = g.resolution_m;
  grid_.origin = g.origin;
  const std::vector<float> factor = StepFactors(g, costs);
  cost_m_.assign(g.cells.size(), kUnreached);
  Queue queue;
  Seed(g, goal, factor, costs.need_m + g.resolution_m, &cost_m_, &queue);
  const float res = static_cast<float>(g.resolution_m);
  constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!queue.empty()) {
    const Frontier f = queue.top();
    queue.pop();
    if (f.cost > cost_m_[f.cell]) continue;  // a stale entry
    const int x = f.cell % g.width, y = f.cell / g.width;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
      const int n = ny * g.width + nx;
      if (factor[n] == 0.0f) continue;
      // The step's length, priced half by each cell it crosses.
      const float step = (k < 4 ? res : res * static_cast<float>(M_SQRT2)) * 0.5f *
                         (factor[n] + std::max(factor[f.cell], 1.0f));
      if (f.cost + step < cost_m_[n]) {
        cost_m_[n] = f.cost + step;
        queue.push({cost_m_[n], n});
      }
    }
  }
  for (float c : cost_m_) reaches_ = reaches_ || c < kUnreached;
}

double RouteField::Cost(const Eigen::Vector2d& p) const {
  const double u = (p.x() - grid_.origin.x()) / grid_.resolution_m;
  const double v = (p.y() - grid_.origin.y()) / grid_.resolution_m;
  if (u < 0 || v < 0 || u >= grid_.width || v >= grid_.height) return kUnreached;
  return cost_m_[static_cast<size_t>(v) * grid_.width + static_cast<size_t>(u)];
}

std::optional<RouteField::Lead> RouteField::LeadFrom(const Eigen::Vector2d& from,
                                                     double radius_m) const {
  const FreeSpaceGrid& g = grid_;
  const auto index = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(static_cast<int>(std::floor((p.x() - g.origin.x()) / g.resolution_m)),
                           static_cast<int>(std::floor((p.y() - g.origin.y()) / g.resolution_m)));
  };
  const auto cost = [&](const Eigen::Vector2i& c) {
    const bool in = c.x() >= 0 && c.y() >= 0 && c.x() < g.width && c.y() < g.height;
    return in ? cost_m_[static_cast<size_t>(c.y()) * g.width + c.x()] : kUnreached;
  };
  // The start: the cell of `from`, or the cheapest way in within the radius when that one has
  // none (the robot within an obstacle's footprint), priced by the straight step to it.
  const Eigen::Vector2i at = index(from);
  Eigen::Vector2i start = at;
  double start_cost = cost(at);
  if (!std::isfinite(start_cost)) {
    const int r = static_cast<int>(std::ceil(radius_m / g.resolution_m));
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const Eigen::Vector2i c = at + Eigen::Vector2i(dx, dy);
        const double d = (g.Center(c.x(), c.y()) - from).norm();
        if (d <= radius_m && cost(c) + d < start_cost) start = c, start_cost = cost(c) + d;
      }
    }
    if (!std::isfinite(start_cost)) return std::nullopt;
  }
  // Down the field, neighbour by cheapest neighbour, until `radius_m` from `from` (or the goal).
  Eigen::Vector2i c = start;
  while ((g.Center(c.x(), c.y()) - from).norm() < radius_m) {
    Eigen::Vector2i next = c;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector2i n = c + Eigen::Vector2i(dx, dy);
        if (cost(n) < cost(next)) next = n;
      }
    }
    if (next == c) break;
    c = next;
  }
  const Eigen::Vector2d to = g.Center(c.x(), c.y()) - from;
  if (to.norm() < 1e-9) return std::nullopt;
  return Lead{std::atan2(to.y(), to.x()), start_cost};
}

}  // namespace omninav::planning
