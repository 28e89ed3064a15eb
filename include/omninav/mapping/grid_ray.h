#pragma once

#include <cmath>
#include <limits>

#include "omninav/mapping/grid_index.h"

namespace omninav::mapping {

// Exact traversal of the grid cells a 2D ray passes through, in order (Amanatides & Woo):
// every cell whose interior the ray crosses between distance 0 and `max_range_m`, with the
// along-ray distances at which the ray enters and leaves it.
//
//   for (GridRayIterator it(origin, dir, 5.0, 0.05); !it.done(); it.Next()) {
//     use(it.cell(), it.t_enter(), it.t_exit());
//   }
class GridRayIterator {
 public:
  // `dir` must be a unit vector.
  GridRayIterator(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range_m,
                  double resolution_m)
      : cell_(WorldToCell(origin, resolution_m)), max_range_(max_range_m) {
    const double inf = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      const double o = origin[k];
      const double d = dir[k];
      const int c = k == 0 ? cell_.x : cell_.y;
      if (d > 0) {
        step_[k] = 1;
        t_max_[k] = ((c + 1) * resolution_m - o) / d;
        t_delta_[k] = resolution_m / d;
      } else if (d < 0) {
        step_[k] = -1;
        t_max_[k] = (c * resolution_m - o) / d;
        t_delta_[k] = -resolution_m / d;
      } else {
        step_[k] = 0;
        t_max_[k] = inf;
        t_delta_[k] = inf;
      }
    }
    t_exit_ = std::min(std::min(t_max_[0], t_max_[1]), max_range_);
  }

  // The same traversal from the first cell the ray leaves beyond `start_m`: the boundaries
  // it crosses before are counted, not walked (the distances are then computed from the
  // origin directly, where the walk adds them up: they agree to rounding).
  GridRayIterator(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range_m,
                  double resolution_m, double start_m)
      : GridRayIterator(origin, dir, max_range_m, resolution_m) {
    if (start_m <= t_exit_) return;
    int crossed[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      if (step_[k] == 0) continue;
      // Boundaries at t_max_ + m t_delta_ (m = 0, 1, ...): those at or before start_m.
      int m = static_cast<int>(std::max(0.0, std::floor((start_m - t_max_[k]) / t_delta_[k])));
      while (m > 0 && t_max_[k] + m * t_delta_[k] > start_m) --m;
      while (t_max_[k] + m * t_delta_[k] <= start_m) ++m;
      crossed[k] = m;
    }
    t_enter_ = 0.0;
    for (int k = 0; k < 2; ++k) {
      if (crossed[k] == 0) continue;
      const int c = (k == 0 ? cell_.x : cell_.y) + step_[k] * crossed[k];
      (k == 0 ? cell_.x : cell_.y) = c;
      const double o = origin[k], d = dir[k];
      // The boundary the ray crossed last on this axis, and the next one, from the origin.
      const double last = ((step_[k] > 0 ? c : c + 1) * resolution_m - o) / d;
      t_enter_ = std::max(t_enter_, last);
      t_max_[k] = ((step_[k] > 0 ? c + 1 : c) * resolution_m - o) / d;
    }
    t_enter_ = std::min(t_enter_, max_range_);
    t_exit_ = std::min(std::min(t_max_[0], t_max_[1]), max_range_);
  }

  bool done() const { return t_enter_ >= max_range_; }
  const CellIndex& cell() const { return cell_; }
  double t_enter() const { return t_enter_; }
  double t_exit() const { return t_exit_; }
  // Distance along the ray to the middle of its passage through the cell.
  double t_mid() const { return 0.5 * (t_enter_ + t_exit_); }

  void Next() {
    t_enter_ = t_exit_;
    if (t_max_[0] < t_max_[1]) {
      cell_.x += step_[0];
      t_max_[0] += t_delta_[0];
    } else {
      cell_.y += step_[1];
      t_max_[1] += t_delta_[1];
    }
    t_exit_ = std::min(std::min(t_max_[0], t_max_[1]), max_range_);
  }

 private:
  CellIndex cell_;
  double max_range_;
  double t_enter_ = 0.0;
  double t_exit_ = 0.0;
  int step_[2] = {0, 0};
  double t_max_[2] = {0.0, 0.0};
  double t_delta_[2] = {0.0, 0.0};
};

}  // namespace omninav::mapping
