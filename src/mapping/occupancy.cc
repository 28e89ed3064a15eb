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

double BayesUpdater::Probability(const LayerCell& cell) const {
  return FromLogit(cell.touched ? cell.log_odds : prior_);
}

}  // namespace omninav::mapping
