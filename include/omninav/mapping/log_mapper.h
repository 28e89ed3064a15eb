#pragma once

#include <functional>
#include <string>
#include <vector>

#include "omninav/core/pose_source.h"
#include "omninav/core/trajectory.h"
#include "omninav/io/record_source.h"
#include "omninav/mapping/map_builder.h"

namespace omninav::mapping {

// The pose sources (core/pose_source.h); mapping takes kEgomotion and kSlam as a trajectory
// estimated beforehand.
using omninav::PoseSource;

struct MapLogOptions {
  PoseSource pose_source = PoseSource::kTruth;
  // kEgomotion and kSlam: the robot's trajectory, estimated beforehand (egomotion::TrackLog).
  const Trajectory* poses = nullptr;
  double from_s = -1e300;  // records outside [from_s, to_s] are not mapped
  double to_s = 1e300;
  // Called after each mapped observation with its time; may throw Interrupted.
  std::function<void(double)> progress;
  // Checked before each record: true stops the run cleanly (what was read is mapped and the
  // result says `stopped`), e.g. on Ctrl-C.
  std::function<bool()> stop;
  // Called after each stereo frame is mapped, with the pose it was mapped at.
  std::function<void(const StereoRecord&, const Pose2&)> on_stereo;
};

struct MapLogResult {
  long stereo_frames = 0;
  long lrf_scans = 0;
  long without_pose = 0;  // observations outside the pose source's time span
  bool stopped = false;   // options.stop asked to end before the log did
  Trajectory poses;       // the pose source's trajectory (robot in world)
  Trajectory truth;       // TRUTH records, when the log has them
  Trajectory odometry;    // ODOM records
  // Time stamps of the LASER and STEREO records read within [from_s, to_s] (for
  // mapping::AnalyzeStream and CheckOdometry).
  std::vector<double> lrf_times, stereo_times;
  // Time per observation, milliseconds: stereo and LRF map updates.
  std::vector<double> stereo_ms, lrf_ms;
};

// Streams a log into `builder`: each LASER and STEREO record is inserted at the robot pose
// interpolated from the pose source at its time (for truth and odometry, the record waits
// until a pose at or after its time has been read). Throws what the source throws, and
// std::invalid_argument for kEgomotion or kSlam without `poses`.
MapLogResult MapLog(io::RecordSource& source, MapBuilder* builder, const MapLogOptions& options);

}  // namespace omninav::mapping
