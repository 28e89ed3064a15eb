#pragma once

#include <optional>

#include "omninav/mapping/inserters.h"
#include "omninav/mapping/movers.h"
#include "omninav/mapping/occupancy_map.h"

namespace omninav::mapping {

// The map of Secs. II and III with its two inserters: the passive OccupancyMap (layers,
// tree, heights, queries) that a StereoInserter and an LrfInserter write observations into,
// and the MoverTracker (issue 17) that keeps what moves out of both.
// Each Insert*() is one observation: every cell receives at most one event from it (O wins
// over not-O, not-O over "no measurement").
class MapBuilder : public OccupancyMap {
 public:
  MapBuilder(const MappingOptions& options, const SensorConfig& sensors)
      : OccupancyMap(options, sensors),
        stereo_(options, sensors),
        lrf_(options, sensors),
        movers_(options.movers, sensors.lrf, options.grid.resolution_m) {}

  // One disparity image taken at robot pose world_T_robot, at time_s (the movers' footprints
  // are predicted to it; without a time, where the last scan saw them).
  void InsertStereo(const DisparityImage& image, const Pose2& world_T_robot,
                    std::optional<double> time_s = std::nullopt) {
    stereo_.Insert(image, world_T_robot, this, &counters_,
                   movers_.DiscsAt(time_s.value_or(last_scan_s_)));
  }
  // One LRF scan taken at robot pose world_T_robot: the movers tracked, then the scan in.
  void InsertScan(const LaserRecord& scan, const Pose2& world_T_robot) {
    movers_.Update(scan, world_T_robot, *this);
    last_scan_s_ = scan.time_s;
    lrf_.Insert(scan, world_T_robot, this, &counters_, movers_.beams());
  }

  const MapCounters& counters() const { return counters_; }
  const MoverTracker& movers() const { return movers_; }

 private:
  StereoInserter stereo_;
  LrfInserter lrf_;
  MoverTracker movers_;
  MapCounters counters_;
  double last_scan_s_ = 0.0;
};

}  // namespace omninav::mapping
