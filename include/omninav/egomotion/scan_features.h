#pragma once

#include <vector>

#include "omninav/core/options.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/point_alignment.h"

namespace omninav::egomotion {

// The returns of a scan as points in the LRF frame (m), in beam order; `beams` gets the beam
// index of each point.
Points2 ScanToPoints(const LaserRecord& scan, const LrfConfig& lrf,
                     std::vector<int>* beams = nullptr);

// Distinctive points (Sec. IV-A): small segments isolated in front of what is behind them -
// legs of tables and chairs - as the centroid of their returns, in the LRF frame. Occlusion
// edges of larger objects move with the viewpoint and are not features.
Points2 ExtractPointFeatures(const LaserRecord& scan, const LrfConfig& lrf,
                             const PointFeatureOptions& options = {});

}  // namespace omninav::egomotion
