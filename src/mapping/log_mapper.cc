#include "omninav/mapping/log_mapper.h"

#include <deque>

namespace omninav::mapping {

const char* PoseSourceName(PoseSource source) {
  switch (source) {
    case PoseSource::kTruth:
      return "truth";
    case PoseSource::kOdometry:
      return "odometry";
  }
  return "?";
}

MapLogResult MapLog(io::RecordSource& source, MapBuilder* builder, const MapLogOptions& options) {
  MapLogResult result;
  std::deque<Record> pending;  // observations waiting for a pose after their time
  Trajectory& poses = options.pose_source == PoseSource::kTruth ? result.truth : result.odometry;

  auto insert = [&](const Record& r, const Pose2& pose) {
    if (const auto* scan = std::get_if<LaserRecord>(&r)) {
      builder->InsertScan(*scan, pose);
      ++result.lrf_scans;
    } else if (const auto* st = std::get_if<StereoRecord>(&r)) {
      builder->InsertStereo(st->disparity, pose);
      ++result.stereo_frames;
    }
    if (options.progress) options.progress(RecordTime(r));
  };
  auto flush = [&](bool at_end) {
    while (!pending.empty()) {
      const double t = RecordTime(pending.front());
      if (!poses.empty() && t <= poses.poses().back().time_s) {
        if (const auto pose = poses.At(t)) {
          insert(pending.front(), *pose);
        } else {
          ++result.without_pose;  // before the first pose
        }
      } else if (at_end) {
        ++result.without_pose;
      } else {
        break;
      }
      pending.pop_front();
    }
  };

  while (auto record = source.Next()) {
    const double t = RecordTime(*record);
    if (const auto* odom = std::get_if<OdomRecord>(&*record)) {
      result.odometry.Add(t, odom->odom_T_robot);
    } else if (const auto* truth = std::get_if<TruthRecord>(&*record)) {
      result.truth.Add(t, truth->world_T_robot);
    } else if (t >= options.from_s && t <= options.to_s) {
      pending.push_back(std::move(*record));
    }
    flush(false);
  }
  flush(true);
  result.poses = poses;
  return result;
}

}  // namespace omninav::mapping
