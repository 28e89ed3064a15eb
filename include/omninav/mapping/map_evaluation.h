#pragma once

#include "omninav/core/trajectory.h"
#include "omninav/io/map_server.h"
#include "omninav/mapping/map_builder.h"

namespace omninav::mapping {

// The map accuracy figures of the mapping issue, against a ground-truth occupancy map.
struct MapAccuracy {
  long truth_occupied_observed = 0;  // truth-occupied cells that either layer observed
  long false_free = 0;               // ... of which the free-space map says free
  long truth_free_near_path = 0;     // truth-free cells within `near_path_m` of the path,
                                     // connected to it through truth-free cells
  long free_near_path = 0;           // ... of which the free-space map says free
  double false_free_share() const {  // safety: should be tiny
    return truth_occupied_observed ? static_cast<double>(false_free) / truth_occupied_observed
                                   : 0.0;
  }
  double free_coverage() const {  // usefulness: should be high
    return truth_free_near_path ? static_cast<double>(free_near_path) / truth_free_near_path : 0.0;
  }
};

// `truth` uses the map_server convention (0 occupied) on a grid aligned with the map's;
// `path` is the true trajectory.
MapAccuracy EvaluateMap(const MapBuilder& map, const io::GrayMap& truth, const Trajectory& path,
                        double near_path_m = 3.0);

}  // namespace omninav::mapping
