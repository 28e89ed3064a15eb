#pragma once

#include "omninav/mapping/inserters.h"
#include "omninav/mapping/occupancy_map.h"

namespace omninav::mapping {

// The map of Secs. II and III with its two inserters: the passive OccupancyMap (layers,
// tree, heights, queries) that a StereoInserter and an LrfInserter write observations into.
// Each Insert*() is one observation: every cell receives at most one event from it (O wins
// over not-O, not-O over "no measurement").
class MapBuilder : public OccupancyMap {
 public:
  MapBuilder(const MappingOptions& options, const SensorConfig& sensors)
      : OccupancyMap(options, sensors), stereo_(options, sensors), lrf_(options, sensors) {}

  // One disparity image taken at robot pose world_T_robot.
  void InsertStereo(const DisparityImage& image, const Pose2& world_T_robot) {
    stereo_.Insert(image, world_T_robot, this, &counters_);
  }
  // One LRF scan taken at robot pose world_T_robot.
  void InsertScan(const LaserRecord& scan, const Pose2& world_T_robot) {
    lrf_.Insert(scan, world_T_robot, this, &counters_);
  }

  const MapCounters& counters() const { return counters_; }

 private:
  StereoInserter stereo_;
  LrfInserter lrf_;
  MapCounters counters_;
};

}  // namespace omninav::mapping
