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

// The running mean and variance of the obstacle heights observed at a cell (Sec. III).
struct HeightStats {
  float mean_m = 0.0f;
  float m2 = 0.0f;             // sum of squared deviations (Welford)
  float bottom_m = 1e9f;       // the lowest obstacle voxel ever seen in the column (centre)
  float bottom_mean_m = 0.0f;  // the mean of the observed bottoms
  uint16_t n = 0;
  uint16_t at_plane_n = 0;  // observations with voxels across the LRF's scan plane
  // One observation: the top of the obstacle in the cell, and its bottom.
  void Add(double top, double bottom) {
    bottom_m = std::min(bottom_m, static_cast<float>(bottom));
    bottom_mean_m = static_cast<float>(bottom_mean_m + (bottom - bottom_mean_m) / (n + 1));
    Add(top);
  }
  void Add(double h) {
    ++n;
    const double delta = h - mean_m;
    mean_m = static_cast<float>(mean_m + delta / n);
    m2 = static_cast<float>(m2 + delta * (h - mean_m));
  }
  double variance() const { return n > 1 ? m2 / (n - 1) : 0.0; }
  double sigma() const { return std::sqrt(variance()); }
};

// Everything the map keeps per 2D cell.
struct MapCell {
  LayerCell stereo;
  LayerCell lrf;
  // The heights observed in the cell's OctoMap column, frame by frame (reset when later
  // views have looked through every voxel of the column), and which levels of the column
  // the tree holds a voxel at (so that lines of sight look up only those), kept by the map
  // with every update of the tree.
  HeightStats height;
  uint64_t column_present = 0;
  uint64_t column_occupied = 0;  // ... and which of them are occupied (p > 0.5)
};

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
  void Occupied(LayerCell* cell, int level = kLevels) const;
  // Event not-O (the cell is seen free): eq. (2).
  void Free(LayerCell* cell) const;
  // The direction had no range measurement: only the count grows.
  void NoMeasurement(LayerCell* cell) const;

  double Probability(const LayerCell& cell) const;
  CellClass Classify(const LayerCell& cell) const;

 private:
  void Add(LayerCell* cell, float delta) const;

  float prior_;
  float hit_[kLevels + 1];  // log(P(O|E) / P(O|not E)), by level
  float miss_;              // log((1 - P(O|E)) / (1 - P(O|not E)))
  float min_;
  float max_;
  float obstacle_;
  float free_;
  int threshold_;
};

// Sec. II-B.2: free when both say free, or one says free and the other is undecided with
// observation; otherwise occupied. With `stereo_present` false (an LRF-only log), the LRF
// class alone decides.
bool FusedFree(CellClass stereo, CellClass lrf, bool stereo_present = true);

}  // namespace omninav::mapping
