#pragma once

#include "omninav/core/options.h"
#include "omninav/mapping/occupancy.h"
#include "omninav/mapping/occupancy_map.h"

namespace omninav::mapping {

// The visibility check of Sec. III, eq. (3), for one stereo line of sight: from the camera
// at height H to the newly seen point at horizontal range d and height h. An old obstacle at
// range d1 on the way, with the height statistics of its column (mean mu, sigma), does not
// conflict with the observation when mu + k sigma <= (h - H) d1 / d + H - it lies below the
// line of sight and the view passed over it - and its free update is then left out.
class VisibilityCheck {
 public:
  VisibilityCheck(const MappingOptions& options, double camera_height_m, double range_m,
                  double height_m, double resolution_m, const BayesUpdater& stereo)
      : options_(options),
        H_(camera_height_m),
        d_(range_m),
        h_(height_m),
        res_(resolution_m),
        stereo_(stereo) {}

  // An obstacle recognised as such: one of the stereo layer whose height was measured often
  // enough to be trusted (one far, noisy view leaves blur that eq. (3) would mistake
  // for an obstacle in front).
  bool IsOldObstacle(const OccupancyMap& map, const CellIndex& c) const {
    return map.heights(c).n >= options_.visibility_min_heights &&
           stereo_.Classify(map.layers(c).stereo) == CellClass::kObstacle;
  }
  // Eq. (3). An old obstacle no taller than the newly seen point (within its spread, and one
  // voxel) is below the line of sight too: the line descends from H > h to h, and testing
  // mu + k sigma against it there would call the near half of a flat top, seen at a grazing
  // angle from its far half, a conflict.
  bool BelowLineOfSight(const HeightStats& c, double d1) const {
    const double k = options_.visibility_sigma_factor;
    return c.mean_m + k * c.sigma() <= (h_ - H_) * d1 / d_ + H_ ||
           c.mean_m - k * c.sigma() <= h_ + res_;
  }
  // `cell` mode: the free update of a cell at range d1 is left out for an old obstacle
  // below the line of sight.
  bool KeepsOldObstacle(const OccupancyMap& map, const CellIndex& c, double d1) const {
    return IsOldObstacle(map, c) && BelowLineOfSight(map.heights(c), d1);
  }

 private:
  const MappingOptions& options_;
  double H_, d_, h_, res_;
  const BayesUpdater& stereo_;
};

}  // namespace omninav::mapping
