#include "omninav/egomotion/correlative.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace omninav::egomotion {
namespace {

constexpr int kMaxLikelihood = 255;

Points2 WithinRange(const Points2& points, double max_range_m, double min_spacing_m = 0.0) {
  Points2 out;
  out.reserve(points.size());
  for (const auto& p : points) {
    if (p.squaredNorm() > max_range_m * max_range_m) continue;
    if (!out.empty() && (p - out.back()).squaredNorm() < min_spacing_m * min_spacing_m) continue;
    out.push_back(p);
  }
  return out;
}

}  // namespace

Points2 ThinPoints(const Points2& points, const CorrelativeOptions& options) {
  return WithinRange(points, options.max_range_m, options.search_spacing_m);
}

LikelihoodGrid::LikelihoodGrid(const Points2& all_points, const CorrelativeOptions& options)
    : options_(options) {
  const Points2 points = WithinRange(all_points, options.max_range_m);
  if (points.empty()) return;
  const double res = options.resolution_m;
  const int kernel = static_cast<int>(std::ceil(3.0 * options.sigma_m / res));
  Eigen::Vector2d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // The kernel's rows padded with zeros to whole blocks of kLanes bytes, which the stamping
  // below takes a block at a time (a vector max); the grid has room for the padding on the
  // right.
  constexpr int kLanes = 16;
  const int span = (2 * kernel + 1 + kLanes - 1) / kLanes * kLanes;
  origin_ = lo - Eigen::Vector2d::Constant((kernel + 1) * res);
  w_ = static_cast<int>((hi.x() - origin_.x()) / res) + 1 + std::max(kernel + 1, span - kernel);
  h_ = static_cast<int>((hi.y() - origin_.y()) / res) + kernel + 2;
  // Level 0: the likelihood field, max over the points' kernels.
  std::vector<uint8_t> fine(static_cast<size_t>(w_) * h_, 0);
  std::vector<uint8_t> stamp(static_cast<size_t>(2 * kernel + 1) * span, 0);
  for (int dy = -kernel; dy <= kernel; ++dy) {
    for (int dx = -kernel; dx <= kernel; ++dx) {
      const double d2 = (dx * dx + dy * dy) * res * res;
      stamp[(dy + kernel) * span + dx + kernel] = static_cast<uint8_t>(
          std::lround(kMaxLikelihood * std::exp(-d2 / (2.0 * options.sigma_m * options.sigma_m))));
    }
  }
  // The points of one cell stamp the same kernel: each occupied cell is stamped once (a
  // local map's keys see the same walls; near surfaces are sampled densely). The mark is
  // overwritten by the kernel's centre.
  std::vector<size_t> occupied;
  occupied.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Array2i c = Cell(p);
    const size_t i = static_cast<size_t>(c.y()) * w_ + c.x();
    if (fine[i] == 0) {
      fine[i] = 1;
      occupied.push_back(i);
    }
  }
  for (const size_t i : occupied) {
    for (int dy = -kernel; dy <= kernel; ++dy) {
      uint8_t* __restrict row = fine.data() + i + static_cast<std::ptrdiff_t>(dy) * w_ - kernel;
      const uint8_t* __restrict s = &stamp[(dy + kernel) * span];
      for (int x = 0; x < span; x += kLanes) {
        for (int j = 0; j < kLanes; ++j) row[x + j] = std::max(row[x + j], s[x + j]);
      }
    }
  }
  levels_.push_back(std::move(fine));
  level_w_.push_back(w_);
  level_h_.push_back(h_);
  // Levels h >= 1: blocks of 2^h fine cells, each holding the max over itself and its right,
  // upper and diagonal neighbours - a point shifted by up to 2^h - 1 cells stays in them.
  // Stored shifted by one block so that block -1 (reached from cells left of the grid) exists.
  const int n = static_cast<int>(std::ceil(options.window_m / res));
  int depth = 0;
  while ((1 << depth) < n) ++depth;
  levels_.reserve(depth + 1);   // `prev` below points into it on the first level
  std::vector<uint8_t> blocks;  // plain block maxima of the level below (the field itself first)
  const std::vector<uint8_t>* prev = &levels_[0];
  int bw = w_, bh = h_;
  for (int h = 1; h <= depth; ++h) {
    const int nw = (bw + 1) / 2, nh = (bh + 1) / 2;
    std::vector<uint8_t> next(static_cast<size_t>(nw) * nh, 0);
    for (int Y = 0; Y < nh; ++Y) {
      // Rows 2Y and 2Y + 1 (the last row alone when bh is odd), two cells at a time.
      const uint8_t* __restrict a = prev->data() + static_cast<size_t>(2 * Y) * bw;
      const uint8_t* __restrict b = 2 * Y + 1 < bh ? a + bw : a;
      uint8_t* __restrict out = next.data() + static_cast<size_t>(Y) * nw;
      for (int X = 0; X < bw / 2; ++X) {
        out[X] = std::max(std::max(a[2 * X], a[2 * X + 1]), std::max(b[2 * X], b[2 * X + 1]));
      }
      if (bw % 2 == 1) out[nw - 1] = std::max(a[bw - 1], b[bw - 1]);
    }
    // Dilated: D(X, Y) = max of blocks X..X+1, Y..Y+1; stored at (X + 1, Y + 1).
    const int dw = nw + 1, dh = nh + 1;
    std::vector<uint8_t> rows(static_cast<size_t>(dw) * nh, 0);  // max of blocks X, X + 1
    for (int y = 0; y < nh; ++y) {
      const uint8_t* __restrict in = next.data() + static_cast<size_t>(y) * nw;
      uint8_t* __restrict out = rows.data() + static_cast<size_t>(y) * dw;
      out[0] = in[0];
      for (int X = 0; X + 1 < nw; ++X) out[X + 1] = std::max(in[X], in[X + 1]);
      out[nw] = in[nw - 1];
    }
    // ... and of rows Y, Y + 1: the first and the last row of the dilated level have one.
    std::vector<uint8_t> dilated(static_cast<size_t>(dw) * dh, 0);
    std::copy(rows.begin(), rows.begin() + dw, dilated.begin());
    for (int Y = 0; Y + 1 < nh; ++Y) {
      const uint8_t* __restrict a = rows.data() + static_cast<size_t>(Y) * dw;
      const uint8_t* __restrict b = a + dw;
      uint8_t* __restrict out = dilated.data() + static_cast<size_t>(Y + 1) * dw;
      for (int X = 0; X < dw; ++X) out[X] = std::max(a[X], b[X]);
    }
    std::copy(rows.end() - dw, rows.end(), dilated.begin() + static_cast<size_t>(nh) * dw);
    levels_.push_back(std::move(dilated));
    level_w_.push_back(dw);
    level_h_.push_back(dh);
    blocks = std::move(next);
    prev = &blocks;
    bw = nw;
    bh = nh;
  }
}

Eigen::Array2i LikelihoodGrid::Cell(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d c = (p - origin_) / options_.resolution_m;
  return {static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y()))};
}

long LikelihoodGrid::SumAt(int h, const std::vector<Eigen::Array2i>& cells, int tx, int ty) const {
  const uint8_t* level = levels_[h].data();
  const unsigned w = static_cast<unsigned>(level_w_[h]), rows = static_cast<unsigned>(level_h_[h]);
  const int shift = h == 0 ? 0 : 1;  // levels above the field are stored shifted by one block
  long sum = 0;
  for (const auto& c : cells) {
    // Arithmetic shifts: floor division; a negative cell wraps to a large unsigned one.
    const unsigned x = static_cast<unsigned>(((c.x() + tx) >> h) + shift);
    const unsigned y = static_cast<unsigned>(((c.y() + ty) >> h) + shift);
    if (x < w && y < rows) sum += level[static_cast<size_t>(y) * w + x];
  }
  return sum;
}

double LikelihoodGrid::Score(const Points2& cur, const Pose2& prev_T_cur) const {
  if (levels_.empty()) return 0.0;
  const double r2 = options_.max_range_m * options_.max_range_m;
  const Eigen::Matrix2d R = prev_T_cur.rotation();
  const Eigen::Vector2d t = prev_T_cur.translation();
  double sum = 0.0;
  long n = 0;
  for (const auto& p : cur) {
    if (p.squaredNorm() > r2) continue;
    // Bilinear between cell centres: a score without the lattice's steps, so that a refined
    // motion is not judged worse than the lattice point it came from.
    const Eigen::Vector2d u =
        (R * p + t - origin_) / options_.resolution_m - Eigen::Vector2d(0.5, 0.5);
    const int x = static_cast<int>(std::floor(u.x())), y = static_cast<int>(std::floor(u.y()));
    const double fx = u.x() - x, fy = u.y() - y;
    sum += (1 - fy) * ((1 - fx) * Fine(x, y) + fx * Fine(x + 1, y)) +
           fy * ((1 - fx) * Fine(x, y + 1) + fx * Fine(x + 1, y + 1));
    ++n;
  }
  return n ? sum / (static_cast<double>(kMaxLikelihood) * n) : 0.0;
}

class CorrelativeSearch {
 public:
  CorrelativeSearch(const LikelihoodGrid& grid, const Points2& cur, const Pose2& centre,
                    long min_sum, double window_m, double window_rad)
      : grid_(grid), centre_(centre), best_sum_(min_sum) {
    const CorrelativeOptions& o = grid.options();
    n_ = static_cast<int>(std::ceil(std::min(window_m, o.window_m) / o.resolution_m));
    depth_ = static_cast<int>(grid.levels_.size()) - 1;
    while (depth_ > 0 && (1 << (depth_ - 1)) >= n_) --depth_;
    const int steps =
        static_cast<int>(std::floor(std::min(window_rad, o.window_rad) / o.angular_step_rad));
    for (int k = -steps; k <= steps; ++k) {
      const double theta = centre.theta + k * o.angular_step_rad;
      const Eigen::Matrix2d R = Pose2(0.0, 0.0, theta).rotation();
      const Eigen::Vector2d t = centre.translation();
      std::vector<Eigen::Array2i> cells;
      cells.reserve(cur.size());
      for (const auto& p : cur) cells.push_back(grid.Cell(R * p + t));
      rotations_.push_back({theta, std::move(cells)});
    }
  }

  std::optional<CorrelativeResult> Run() {
    struct Node {
      int rotation, tx, ty;
      long bound;
    };
    const int top = 1 << depth_;
    std::vector<Node> roots;
    for (int r = 0; r < static_cast<int>(rotations_.size()); ++r) {
      for (int tx = -n_; tx <= n_; tx += top) {
        for (int ty = -n_; ty <= n_; ty += top)
          roots.push_back({r, tx, ty, Sum(r, depth_, tx, ty)});
      }
    }
    std::sort(roots.begin(), roots.end(),
              [](const Node& a, const Node& b) { return a.bound > b.bound; });
    for (const Node& node : roots) {
      if (node.bound <= best_sum_) break;
      Descend(node.rotation, depth_, node.tx, node.ty);
    }
    if (!found_) return std::nullopt;
    const double res = grid_.options().resolution_m;
    CorrelativeResult result;
    result.prev_T_cur = Pose2(centre_.x + best_tx_ * res, centre_.y + best_ty_ * res,
                              NormalizeAngle(rotations_[best_rotation_].theta));
    result.score = static_cast<double>(best_sum_) /
                   (static_cast<double>(kMaxLikelihood) * rotations_[0].cells.size());
    result.nodes = nodes_;
    return result;
  }

 private:
  long Sum(int r, int h, int tx, int ty) {
    ++nodes_;
    return grid_.SumAt(h, rotations_[r].cells, tx, ty);
  }

  void Descend(int r, int h, int tx, int ty) {
    if (h == 0) {
      const long s = Sum(r, 0, tx, ty);
      if (s > best_sum_) {
        best_sum_ = s;
        best_rotation_ = r;
        best_tx_ = tx;
        best_ty_ = ty;
        found_ = true;
      }
      return;
    }
    const int half = 1 << (h - 1);
    struct Child {
      long bound;
      int tx, ty;
    };
    Child children[4];
    int count = 0;
    for (int dx : {0, half}) {
      for (int dy : {0, half}) {
        if (tx + dx > n_ || ty + dy > n_) continue;
        // Insertion in descending order of bound: the most promising child first.
        Child c{Sum(r, h - 1, tx + dx, ty + dy), tx + dx, ty + dy};
        int k = count++;
        for (; k > 0 && children[k - 1].bound < c.bound; --k) children[k] = children[k - 1];
        children[k] = c;
      }
    }
    for (int i = 0; i < count; ++i) {
      if (children[i].bound <= best_sum_) break;
      Descend(r, h - 1, children[i].tx, children[i].ty);
    }
  }

  struct Rotation {
    double theta;
    std::vector<Eigen::Array2i> cells;
  };
  const LikelihoodGrid& grid_;
  Pose2 centre_;
  int n_ = 0, depth_ = 0;
  std::vector<Rotation> rotations_;
  long best_sum_;
  bool found_ = false;
  int best_rotation_ = 0, best_tx_ = 0, best_ty_ = 0;
  long nodes_ = 0;
};

std::optional<CorrelativeResult> CorrelativeMatch(const LikelihoodGrid& grid, const Points2& cur,
                                                  const Pose2& centre, double min_score,
                                                  double window_m, double window_rad) {
  const Points2 points = ThinPoints(cur, grid.options());
  if (points.empty() || grid.empty()) return std::nullopt;
  const long min_sum = static_cast<long>(
      std::floor(min_score * kMaxLikelihood * static_cast<double>(points.size())));
  const CorrelativeOptions& o = grid.options();
  return CorrelativeSearch(grid, points, centre, min_sum, window_m < 0 ? o.window_m : window_m,
                           window_rad < 0 ? o.window_rad : window_rad)
      .Run();
}

}  // namespace omninav::egomotion
