#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "omninav/egomotion/point_alignment.h"

namespace omninav::egomotion {

// Nearest-neighbour queries within a fixed radius over a scan's points: a uniform bucket
// grid (cells of the query radius, stored as compressed rows), so that a query reads 3x3
// buckets instead of the whole scan.
class NearestPoints {
 public:
  NearestPoints(const Points2& points, double radius_m) : points_(points), cell_(radius_m) {
    if (points.empty()) return;
    Eigen::Vector2d lo = points.front(), hi = points.front();
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    origin_ = lo;
    w_ = static_cast<int>((hi.x() - lo.x()) / cell_) + 1;
    h_ = static_cast<int>((hi.y() - lo.y()) / cell_) + 1;
    start_.assign(static_cast<size_t>(w_) * h_ + 1, 0);
    std::vector<int> bucket(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      bucket[i] = Bucket(points[i]);
      ++start_[bucket[i] + 1];
    }
    for (size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    index_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < points.size(); ++i) index_[fill[bucket[i]]++] = static_cast<int>(i);
  }

  // The index of the nearest point closer than the radius, or -1; `d2` its squared distance.
  int Nearest(const Eigen::Vector2d& q, double* d2 = nullptr) const {
    return Nearest(q, d2, [](int) { return true; });
  }
  // ... among the points `accept(index)` is true of.
  template <class Accept>
  int Nearest(const Eigen::Vector2d& q, double* d2, Accept accept) const {
    int best = -1;
    double best_d2 = cell_ * cell_;
    if (w_ == 0) return best;
    const int cx = static_cast<int>(std::floor((q.x() - origin_.x()) / cell_));
    const int cy = static_cast<int>(std::floor((q.y() - origin_.y()) / cell_));
    for (int y = std::max(0, cy - 1); y <= std::min(h_ - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(w_ - 1, cx + 1); ++x) {
        const int b = y * w_ + x;
        for (int k = start_[b]; k < start_[b + 1]; ++k) {
          const double e = (points_[index_[k]] - q).squaredNorm();
          if (e < best_d2 && accept(index_[k])) {
            best_d2 = e;
            best = index_[k];
          }
        }
      }
    }
    if (d2) *d2 = best_d2;
    return best;
  }

 private:
  int Bucket(const Eigen::Vector2d& p) const {
    const int x = std::min(w_ - 1, static_cast<int>((p.x() - origin_.x()) / cell_));
    const int y = std::min(h_ - 1, static_cast<int>((p.y() - origin_.y()) / cell_));
    return y * w_ + x;
  }

  const Points2& points_;
  double cell_;
  Eigen::Vector2d origin_{0.0, 0.0};
  int w_ = 0, h_ = 0;
  std::vector<int> start_, index_;
};

}  // namespace omninav::egomotion
