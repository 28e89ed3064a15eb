#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "omninav/core/options.h"

namespace omninav::mapping {

inline float Logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
inline double FromLogit(double l) { return 1.0 / (1.0 + std::exp(-l)); }

// One sensor's evidence about one cell: the occupancy probability as log-odds (prior
// included) and the observation count of Sec. II-B.2.
struct LayerCell {
  float log_odds = 0.0f;  // the prior 0.5 until first touched; see Layer::Value
  uint16_t count = 0;
  uint16_t hits = 0;     // how many of the observations were event O
  bool touched = false;  // ever updated by Bayes' rule (count may grow without it)
};

// A cell's obstacle height statistics (Sec. III), derived from its OctoMap column: each
// stereo view of the column (a frame with obstacle points in it) is counted in the tree at
// the voxel of the view's top (HeightNode::views); while the column holds an occupied voxel,
// the statistics are those of the views counted in its voxels, at the voxels' centres; a
// column the misses have emptied has none (they come back if it is occupied again). The map
// keeps the sums in step with every update of the tree.
struct HeightStats {
  int n = 0;           // views, 0 while the column holds no occupied voxel
  int at_plane_n = 0;  // ... of which the obstacle crossed the LRF's scan plane
  float mean_m = 0.0f;
  float sigma_m = 0.0f;  // the views' sample standard deviation
  // The sums over the column's voxels.
  int views = 0, views_across = 0;
  int64_t sum_level = 0;   // sum of views x level (level 0: the column's first voxel)
  int64_t sum_level2 = 0;  // sum of views x level^2

  // Adds (sign +1) or removes (-1) a voxel's views at a level.
  void Change(int sign, int level, int v, int across) {
    const int64_t sv = sign * v, l = level;
    views += static_cast<int>(sv);
    views_across += sign * across;
    sum_level += sv * l;
    sum_level2 += sv * l * l;
  }
  // The statistics for levels centred at z0 + level * res; none when !column_has_obstacle.
  void Derive(bool column_has_obstacle, double z0, double res) {
    if (!column_has_obstacle || views <= 0) {
      n = at_plane_n = 0;
      mean_m = sigma_m = 0.0f;
      return;
    }
    n = views;
    at_plane_n = views_across;
    const double mean_level = static_cast<double>(sum_level) / n;
    mean_m = static_cast<float>(z0 + res * mean_level);
    const double ss = static_cast<double>(sum_level2) - mean_level * sum_level;
    sigma_m = n > 1 ? static_cast<float>(res * std::sqrt(std::max(0.0, ss / (n - 1)))) : 0.0f;
  }
  double sigma() const { return sigma_m; }
  double variance() const { return static_cast<double>(sigma_m) * sigma_m; }
};

// What the map keeps per 2D cell, in two parts stored apart: the two layers, which every
// event and every window reads, and the cell's OctoMap column, which the tree's updates
// and the lines of sight read.
struct CellLayers {
  LayerCell stereo;
  LayerCell lrf;
};

struct CellColumn {
  // The statistics of the views counted in the cell's OctoMap column, and which levels of
  // the column the tree holds a voxel at (so that lines of sight look up only those), kept
  // by the map with every update of the tree.
  HeightStats height;
  uint64_t column_present = 0;
  uint64_t column_occupied = 0;  // ... and which of them are occupied (p > 0.5)
  uint64_t column_held = 0;      // ... and which are not observed free (p >= octree_free_below)
  uint64_t column_at_min = 0;    // ... and which are at the tree's clamping minimum (a miss
  uint64_t column_at_max = 0;    // changes nothing there) or maximum (nor does a hit)
};

// Everything the map keeps per 2D cell, together (a copy, for readers of whole cells).
struct MapCell : CellLayers, CellColumn {};

// Sec. II-B.2, first and second step.
enum class CellClass : uint8_t {
  kUndecidedWithoutObservation = 0,
  kUndecidedWithObservation,
  kFree,
  kObstacle,
};

const char* CellClassName(CellClass c);

// Bayes' rule, eqs. (1) and (2), in log-odds form, for one sensor's observation model.
class BayesUpdater {
 public:
  BayesUpdater(const SensorModelOptions& model, const MappingOptions& options);

  // Event O (an obstacle is detected at the cell): eq. (1). `level` in 1..kLevels weakens
  // the observation model towards uninformative (P(O|E) = P(O|not E) = 0.5) in proportion,
  // for a detection spread over a wide range interval; kLevels is the paper's model.
  static constexpr int kLevels = 16;
  void Occupied(LayerCell* cell, int level = kLevels) const {
    if (cell->hits < UINT16_MAX) ++cell->hits;
    Add(cell, hit_[std::clamp(level, 1, kLevels)]);
  }
  // Event not-O (the cell is seen free): eq. (2); `level` weakens it as for event O.
  void Free(LayerCell* cell, int level = kLevels) const {
    Add(cell, miss_[std::clamp(level, 1, kLevels)]);
  }
  // The direction had no range measurement: only the count grows.
  void NoMeasurement(LayerCell* cell) const {
    if (cell->count < UINT16_MAX) ++cell->count;
  }

  double Probability(const LayerCell& cell) const;
  // Inline: every cell of every window is classified, every event is added.
  CellClass Classify(const LayerCell& cell) const {
    const float l = cell.touched ? cell.log_odds : prior_;
    // Strict comparisons, as in the paper: obstacle if P > 0.7, free space if P < 0.2. A
    // small margin keeps values that equal a threshold in exact arithmetic (0.7 after one
    // stereo hit) on the side the paper puts them.
    constexpr float kEps = 1e-5f;
    if (l > obstacle_ + kEps) return CellClass::kObstacle;
    if (l < free_ - kEps) return CellClass::kFree;
    return cell.count > threshold_ ? CellClass::kUndecidedWithObservation
                                   : CellClass::kUndecidedWithoutObservation;
  }

 private:
  void Add(LayerCell* cell, float delta) const {
    if (!cell->touched) {
      cell->log_odds = prior_;
      cell->touched = true;
    }
    cell->log_odds = std::clamp(cell->log_odds + delta, min_, max_);
    if (cell->count < UINT16_MAX) ++cell->count;
  }

  float prior_;
  float hit_[kLevels + 1];   // log(P(O|E) / P(O|not E)), by level
  float miss_[kLevels + 1];  // log((1 - P(O|E)) / (1 - P(O|not E))), by level
  float min_;
  float max_;
  float obstacle_;
  float free_;
  int threshold_;
};

// Sec. II-B.2: free when both say free, or one says free and the other is undecided with
// observation; otherwise occupied. With `stereo_present` false (an LRF-only log), the LRF
// class alone decides.
inline bool FusedFree(CellClass stereo, CellClass lrf, bool stereo_present = true) {
  if (!stereo_present) return lrf == CellClass::kFree;
  if (stereo == CellClass::kFree) {
    return lrf == CellClass::kFree || lrf == CellClass::kUndecidedWithObservation;
  }
  return lrf == CellClass::kFree && stereo == CellClass::kUndecidedWithObservation;
}

}  // namespace omninav::mapping
