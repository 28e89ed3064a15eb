#include "omninav/mapping/occupancy.h"

#include <algorithm>

namespace omninav::mapping {

const char* CellClassName(CellClass c) {
  switch (c) {
    case CellClass::kUndecidedWithoutObservation:
      return "undecided without observation";
    case CellClass::kUndecidedWithObservation:
      return "undecided with observation";
    case CellClass::kFree:
      return "free space";
    case CellClass::kObstacle:
      return "obstacle";
  }
  return "?";
}

BayesUpdater::BayesUpdater(const SensorModelOptions& model, const MappingOptions& options)
    : prior_(Logit(options.prior)),
      min_(Logit(options.clamp_min)),
      max_(Logit(options.clamp_max)),
      obstacle_(Logit(options.obstacle_threshold)),
      free_(Logit(options.free_threshold)),
      threshold_(model.observation_threshold) {
  for (int level = 0; level <= kLevels; ++level) {
    const double w = static_cast<double>(level) / kLevels;
    const double p_occ = 0.5 + w * (model.p_detect_given_occupied - 0.5);
    const double p_free = 0.5 + w * (model.p_detect_given_free - 0.5);
    hit_[level] = static_cast<float>(std::log(p_occ / p_free));
    miss_[level] = static_cast<float>(std::log((1.0 - p_occ) / (1.0 - p_free)));
  }
}

void BayesUpdater::Add(LayerCell* cell, float delta) const {
  if (!cell->touched) {
    cell->log_odds = prior_;
    cell->touched = true;
  }
  cell->log_odds = std::clamp(cell->log_odds + delta, min_, max_);
  if (cell->count < UINT16_MAX) ++cell->count;
}

void BayesUpdater::Occupied(LayerCell* cell, int level) const {
  if (cell->hits < UINT16_MAX) ++cell->hits;
  Add(cell, hit_[std::clamp(level, 1, kLevels)]);
}
void BayesUpdater::Free(LayerCell* cell, int level) const {
  Add(cell, miss_[std::clamp(level, 1, kLevels)]);
}

void BayesUpdater::NoMeasurement(LayerCell* cell) const {
  if (cell->count < UINT16_MAX) ++cell->count;
}

double BayesUpdater::Probability(const LayerCell& cell) const {
  return FromLogit(cell.touched ? cell.log_odds : prior_);
}

CellClass BayesUpdater::Classify(const LayerCell& cell) const {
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

bool FusedFree(CellClass stereo, CellClass lrf, bool stereo_present) {
  if (!stereo_present) return lrf == CellClass::kFree;
  if (stereo == CellClass::kFree) {
    return lrf == CellClass::kFree || lrf == CellClass::kUndecidedWithObservation;
  }
  return lrf == CellClass::kFree && stereo == CellClass::kUndecidedWithObservation;
}

}  // namespace omninav::mapping
