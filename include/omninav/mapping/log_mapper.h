#pragma once

#include <functional>
#include <string>

#include "omninav/core/trajectory.h"
#include "omninav/io/record_source.h"
#include "omninav/mapping/map_builder.h"

namespace omninav::mapping {

// Where the sensor poses come from. (Ego-motion joins in the ego-motion issue.)
enum class PoseSource { kTruth, kOdometry };

const char* PoseSourceName(PoseSource source);

struct MapLogOptions {
  PoseSource pose_source = PoseSource::kTruth;
  double from_s = -1e300;  // records outside [from_s, to_s] are not mapped
  double to_s = 1e300;
  // Called after each mapped observation with its time; may throw Interrupted.
  std::function<void(double)> progress;
};

struct MapLogResult {
  long stereo_frames = 0;
  long lrf_scans = 0;
  long without_pose = 0;  // observations outside the pose source's time span
  Trajectory poses;       // the pose source's trajectory (robot in world)
  Trajectory truth;       // TRUTH records, when the log has them
  Trajectory odometry;    // ODOM records
};

// Streams a log into `builder`: each LASER and STEREO record is inserted at the robot pose
// interpolated from the pose source at its time (the record waits until a pose at or after
// its time has been read). Throws what the source throws.
MapLogResult MapLog(io::RecordSource& source, MapBuilder* builder, const MapLogOptions& options);

}  // namespace omninav::mapping
