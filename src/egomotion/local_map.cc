#include "omninav/egomotion/local_map.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "omninav/egomotion/estimator.h"

namespace omninav::egomotion {
namespace {

// The correction from `predicted` to `matched` with its component along a direction the
// map does not fix (the weak eigenvector of the refinement's J^T J) taken out.
Pose2 KeepFreeDirection(const Pose2& predicted, const Pose2& matched, const Eigen::Matrix3d& jtj,
                        double degenerate_ratio, bool* degenerate, double* conditioning) {
  const TranslationFix fix(jtj);
  *conditioning = fix.Conditioning();
  *degenerate = fix.Degenerate(degenerate_ratio);
  if (!*degenerate) return matched;
  const Eigen::Vector2d& v = fix.weak_direction;
  const Eigen::Vector2d d = matched.translation() - predicted.translation();
  const Eigen::Vector2d t = predicted.translation() + d - v * v.dot(d);
  return Pose2(t.x(), t.y(), matched.theta);
}

// Cell keys to the index of their averaged point: open addressing with linear probing, one
// allocation for the table (a std::unordered_map allocates a node per cell, thousands per
// rebuild). No key is ~0 (the direction bin takes 3 of its 6 low bits).
class CellSlots {
 public:
  explicit CellSlots(size_t n) {
    while ((size_t{1} << bits_) < 2 * n) ++bits_;
    keys_.assign(size_t{1} << bits_, kEmpty);
    slots_.resize(keys_.size());
  }
  // The index of `key`'s point; `next` when the key is new.
  int Find(uint64_t key, int next) {
    const size_t mask = keys_.size() - 1;
    for (size_t i = (key * 0x9E3779B97F4A7C15ull) >> (64 - bits_);; i = (i + 1) & mask) {
      if (keys_[i] == key) return slots_[i];
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        slots_[i] = next;
        return next;
      }
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  int bits_ = 4;
  std::vector<uint64_t> keys_;
  std::vector<int> slots_;
};

// The points on lines averaged per cell of `cell_m` and direction of their normal (eight bins
// of 45 degrees; the normals face the keys' sensors and are averaged too): the keys' points of
// one wall, a little apart as the keys' poses are, become one line. Points without a normal
// (corners, clutter) stay as they are, and neither the two walls of a corner in one cell nor
// the two faces of a thin wall are mixed: a centroid there would lie on neither (a noise-free
// log then optimises 1.2 cm off the truth).
void AverageInCells(double cell_m, const std::vector<uint8_t>& direction_bin, Points2* points,
                    std::vector<Eigen::Vector2d>* normals, std::vector<char>* has_normal) {
  CellSlots cell_of(points->size());
  Points2 out;
  std::vector<Eigen::Vector2d> out_normals;
  std::vector<char> out_has;
  std::vector<int> count;
  out.reserve(points->size());
  out_normals.reserve(points->size());
  out_has.reserve(points->size());
  count.reserve(points->size());
  for (size_t i = 0; i < points->size(); ++i) {
    const Eigen::Vector2d& p = (*points)[i];
    const Eigen::Vector2d& n = (*normals)[i];
    if (!(*has_normal)[i]) {
      out.push_back(p);
      out_normals.push_back(n);
      out_has.push_back(0);
      count.push_back(1);
      continue;
    }
    const uint64_t bin = direction_bin[i];
    const auto ix = static_cast<uint32_t>(static_cast<int32_t>(std::floor(p.x() / cell_m)));
    const auto iy = static_cast<uint32_t>(static_cast<int32_t>(std::floor(p.y() / cell_m)));
    // 29 bits a coordinate: unique within 8000 km of the origin at 3 cm.
    const uint64_t key =
        (uint64_t(ix & 0x1fffffffu) << 35) | (uint64_t(iy & 0x1fffffffu) << 6) | bin;
    const int c = cell_of.Find(key, static_cast<int>(out.size()));
    if (c == static_cast<int>(out.size())) {
      out.emplace_back(Eigen::Vector2d::Zero());
      out_normals.emplace_back(Eigen::Vector2d::Zero());
      out_has.push_back(1);
      count.push_back(0);
    }
    out[c] += p;
    out_normals[c] += n;
    ++count[c];
  }
  for (size_t c = 0; c < out.size(); ++c) {
    if (!out_has[c]) continue;
    out[c] /= count[c];
    out_normals[c].normalize();
  }
  *points = std::move(out);
  *normals = std::move(out_normals);
  *has_normal = std::move(out_has);
}

// The normal's direction in one of eight bins of 45 degrees.
uint8_t DirectionBin(const Eigen::Vector2d& n) {
  const double direction = std::atan2(n.y(), n.x()) + M_PI;  // [0, 2 pi]
  return static_cast<uint8_t>(std::min(7.0, std::floor(direction / (M_PI / 4.0))));
}

}  // namespace

double LocalScanMap::Score(const Points2& sparse, const Pose2& world_T_lrf) const {
  if (sparse.empty()) return 0.0;
  const double s2 = grid_options_.sigma_m * grid_options_.sigma_m;
  const Eigen::Matrix2d R = world_T_lrf.rotation();
  const Eigen::Vector2d t = world_T_lrf.translation();
  double sum = 0.0;
  for (const auto& p : sparse) {
    double d2 = 0.0;
    if (target_->Nearest(R * p + t, &d2) >= 0) sum += std::exp(-d2 / (2.0 * s2));
  }
  return sum / static_cast<double>(sparse.size());
}

const LikelihoodGrid& LocalScanMap::Grid() const {
  if (!grid_) grid_ = std::make_unique<LikelihoodGrid>(target_->points(), grid_options_);
  return *grid_;
}

LocalScanMap::LocalScanMap(const LocalMapOptions& options, const CorrelativeOptions& grid,
                           const PointToLineOptions& refine, double degenerate_ratio)
    : options_(options),
      grid_options_(grid),
      refine_(refine),
      degenerate_ratio_(degenerate_ratio),
      max_range_m_(options.key_range_m) {
  // The keys' points are in the world frame, already within range of their own scans.
  grid_options_.max_range_m = std::numeric_limits<double>::max() / 4;
  grid_options_.window_m = options_.search_window_m;
}

LocalScanMap::~LocalScanMap() = default;

size_t LocalScanMap::memory_bytes() const {
  size_t bytes = 0;
  for (const Key& k : keys_) {
    bytes += k.points_world.size() * (2 * sizeof(Eigen::Vector2d) + sizeof(char) + sizeof(uint8_t));
  }
  // The likelihood field with its pyramid, and the target's points, normals and index.
  if (grid_) bytes += grid_->memory_bytes();
  if (target_) bytes += target_->points().size() * (2 * sizeof(Eigen::Vector2d) + 3 * sizeof(int));
  return bytes;
}

MapMatch LocalScanMap::Match(const ScanFeatures& scan, const Pose2& predicted) const {
  MapMatch m;
  m.world_T_lrf = predicted;
  if (!target_ || target_->points().empty()) return m;
  m.predicted_score = Score(scan.sparse, predicted);
  Pose2 start = predicted;
  if (m.predicted_score < options_.search_below_score) {
    // The search's score is the likelihood field's (max over the points' kernels), which
    // equals Score's nearest-point likelihood up to the field's resolution.
    if (const auto found = CorrelativeMatch(Grid(), scan.sparse, predicted, 0.0,
                                            options_.search_window_m, options_.search_window_rad)) {
      start = found->prev_T_cur;
      m.searched = true;
    }
  }
  Eigen::Matrix3d jtj;
  int used = 0;
  const Pose2 refined = RefinePointToLine(*target_, scan.points, start, refine_, &jtj, &used);
  if (used == 0) return m;
  const Pose2 matched =
      KeepFreeDirection(predicted, refined, jtj, degenerate_ratio_, &m.degenerate, &m.conditioning);
  const Pose2 correction = Between(predicted, matched);
  const double limit_m = m.searched ? options_.search_window_m : options_.max_correction_m;
  const double limit_rad = m.searched ? options_.search_window_rad : options_.max_correction_rad;
  if (correction.translation().norm() > limit_m || std::fabs(correction.theta) > limit_rad) {
    return m;
  }
  m.score = Score(scan.sparse, matched);
  if (m.score < m.predicted_score - options_.max_score_drop) return m;
  m.world_T_lrf = matched;
  m.accepted = true;
  m.hessian = jtj;
  if (m.degenerate) {
    m.hessian = WithoutDirection(jtj, TranslationFix(jtj).weak_direction);
  }
  return m;
}

bool LocalScanMap::Insert(const ScanFeatures& scan, const Pose2& world_T_lrf) {
  for (const Key& k : keys_) {
    const Pose2 d = Between(k.world_T_lrf, world_T_lrf);
    if (d.translation().norm() < options_.key_distance_m &&
        std::fabs(d.theta) < options_.key_angle_rad) {
      return false;
    }
  }
  Key key;
  key.world_T_lrf = world_T_lrf;
  // Its returns within range, with their normals from its own scan order (once per key).
  Points2 near;
  for (const auto& p : scan.points) {
    if (p.norm() <= max_range_m_) near.push_back(p);  // far returns are too sparse to help
  }
  std::vector<Eigen::Vector2d> normals;
  LineNormals(near, &normals, &key.has_normal);
  const Eigen::Matrix2d R = world_T_lrf.rotation();
  const Eigen::Vector2d t = world_T_lrf.translation();
  for (size_t i = 0; i < near.size(); ++i) {
    key.points_world.push_back(R * near[i] + t);
    key.normals_world.push_back(R * normals[i]);
    key.direction_bin.push_back(key.has_normal[i] ? DirectionBin(key.normals_world.back()) : 0);
  }
  keys_.push_back(std::move(key));
  while (static_cast<int>(keys_.size()) > options_.max_scans) {
    // The key farthest from the robot goes.
    auto farthest = std::max_element(keys_.begin(), keys_.end(), [&](const Key& a, const Key& b) {
      return (a.world_T_lrf.translation() - t).squaredNorm() <
             (b.world_T_lrf.translation() - t).squaredNorm();
    });
    keys_.erase(farthest);
  }
  Rebuild();
  return true;
}

void LocalScanMap::Rebuild() {
  size_t n = 0;
  for (const Key& k : keys_) n += k.points_world.size();
  Points2 points;
  std::vector<Eigen::Vector2d> normals;
  std::vector<char> has_normal;
  std::vector<uint8_t> direction_bin;
  points.reserve(n);
  normals.reserve(n);
  has_normal.reserve(n);
  direction_bin.reserve(n);
  for (const Key& k : keys_) {
    points.insert(points.end(), k.points_world.begin(), k.points_world.end());
    normals.insert(normals.end(), k.normals_world.begin(), k.normals_world.end());
    has_normal.insert(has_normal.end(), k.has_normal.begin(), k.has_normal.end());
    direction_bin.insert(direction_bin.end(), k.direction_bin.begin(), k.direction_bin.end());
  }
  grid_.reset();  // built again when a search needs it
  if (options_.target_cell_m > 0.0) {
    AverageInCells(options_.target_cell_m, direction_bin, &points, &normals, &has_normal);
  }
  target_ = std::make_unique<LineTarget>(std::move(points), std::move(normals),
                                         std::move(has_normal), refine_.max_distance_m, true);
}

}  // namespace omninav::egomotion
