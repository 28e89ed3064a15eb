#pragma once

#include <memory>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/mapping/movers.h"

namespace omninav::mapping {

class OccupancyMap;

// What the updates did, for reports and tests.
struct MapCounters {
  long stereo_frames = 0;
  long stereo_frames_blank = 0;  // left out: fewer matches than MappingOptions::stereo_blank_share
  long lrf_scans = 0;
  long stereo_points = 0;
  long obstacle_voxels_inserted = 0;  // per frame, after deduplication, summed
  long lrf_voxels_inserted = 0;       // the LRF's hits in the tree, per scan, summed
  long voxels_looked_through = 0;     // misses: tree voxels a line of sight passed, summed
  long stereo_rays_skipped = 0;       // free updates left out by the visibility check (ray)
  long stereo_cells_skipped = 0;      // cells left out by the visibility check (cell, ray)
  long stereo_ranges_from_lrf = 0;    // stereo detections placed at the LRF's range
  long lrf_mover_returns = 0;         // LRF returns on tracked movers: no obstacle
  long stereo_mover_points = 0;       // stereo points on tracked movers: left out
};

// Writes disparity images into an OccupancyMap (Sec. II-B.1 and III): the obstacle points
// into the tree's columns, the lines of sight through them, and one event per cell into
// the stereo layer, with the visibility check of eq. (3). stereo_inserter.cc has the steps.
class StereoInserter {
 public:
  StereoInserter(const MappingOptions& options, const SensorConfig& sensors);
  ~StereoInserter();
  StereoInserter(const StereoInserter&) = delete;
  StereoInserter& operator=(const StereoInserter&) = delete;

  // `movers`: footprints whose points stay out of the map (MoverTracker::DiscsAt).
  void Insert(const DisparityImage& image, const Pose2& world_T_robot, OccupancyMap* map,
              MapCounters* counters, const std::vector<MoverDisc>& movers = {});

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Writes LRF scans into an OccupancyMap's LRF layer (Sec. II-B.1): free before each
// return, occupied within its range interval. lrf_inserter.cc has the steps.
class LrfInserter {
 public:
  LrfInserter(const MappingOptions& options, const SensorConfig& sensors);
  ~LrfInserter();
  LrfInserter(const LrfInserter&) = delete;
  LrfInserter& operator=(const LrfInserter&) = delete;

  // `mover_beams`: per beam, 1 where it hit a mover (MoverTracker::beams): free before the
  // return, no obstacle at it.
  void Insert(const LaserRecord& scan, const Pose2& world_T_robot, OccupancyMap* map,
              MapCounters* counters, const std::vector<uint8_t>& mover_beams = {});

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace omninav::mapping
