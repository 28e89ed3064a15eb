#include "omninav/mapping/log_mapper.h"

#include <chrono>
#include <deque>
#include <optional>
#include <stdexcept>

namespace omninav::mapping {

MapLogResult MapLog(io::RecordSource& source, MapBuilder* builder, const MapLogOptions& options) {
  MapLogResult result;
  std::deque<Record> pending;  // observations waiting for a pose after their time
  const bool given =
      options.pose_source == PoseSource::kEgomotion || options.pose_source == PoseSource::kSlam;
  if (given && options.poses == nullptr) {
    throw std::invalid_argument("MapLog: the egomotion and slam pose sources need `poses`");
  }
  const Trajectory& poses = given                                       ? *options.poses
                            : options.pose_source == PoseSource::kTruth ? result.truth
                                                                        : result.odometry;
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };

  auto insert = [&](const Record& r, const Pose2& pose) {
    const auto t0 = Clock::now();
    if (const auto* scan = std::get_if<LaserRecord>(&r)) {
      builder->InsertScan(*scan, pose);
      ++result.lrf_scans;
      result.lrf_ms.push_back(ms_since(t0));
    } else if (const auto* st = std::get_if<StereoRecord>(&r)) {
      builder->InsertStereo(st->disparity, pose, st->time_s);
      ++result.stereo_frames;
      result.stereo_ms.push_back(ms_since(t0));
      if (options.on_stereo) options.on_stereo(*st, pose);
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

  while (true) {
    if (options.stop && options.stop()) {
      result.stopped = true;
      break;
    }
    auto record = source.Next();
    if (!record) break;
    const double t = RecordTime(*record);
    if (const auto* odom = std::get_if<OdomRecord>(&*record)) {
      result.odometry.Add(t, odom->odom_T_robot);
    } else if (const auto* truth = std::get_if<TruthRecord>(&*record)) {
      result.truth.Add(t, truth->world_T_robot);
    } else if (t >= options.from_s && t <= options.to_s) {
      (std::holds_alternative<LaserRecord>(*record) ? result.lrf_times : result.stereo_times)
          .push_back(t);
      pending.push_back(std::move(*record));
    }
    flush(false);
  }
  flush(true);
  result.poses = poses;
  return result;
}

}  // namespace omninav::mapping
