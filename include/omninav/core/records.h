#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "omninav/core/pose2.h"

namespace omninav {

// A panoramic disparity image as stored: row-major, `scale` units per pixel of
// disparity, 0 where the matcher found nothing.
struct DisparityImage {
  int width = 0;
  int height = 0;
  std::vector<uint16_t> data;

  DisparityImage() = default;
  DisparityImage(int w, int h) : width(w), height(h), data(static_cast<size_t>(w) * h, 0) {}
  uint16_t at(int row, int col) const { return data[static_cast<size_t>(row) * width + col]; }
  uint16_t& at(int row, int col) { return data[static_cast<size_t>(row) * width + col]; }
};

// Wheel odometry: the dead-reckoned pose world_T_robot in the odometry frame.
struct OdomRecord {
  double time_s = 0.0;
  Pose2 odom_T_robot;
};

// One LRF scan; ranges in metres, "no return" as the sensor wrote it.
struct LaserRecord {
  double time_s = 0.0;
  std::vector<double> ranges_m;
};

// One omnidirectional stereo frame; `path` is relative to the log directory.
struct StereoRecord {
  double time_s = 0.0;
  std::string path;
  DisparityImage disparity;  // empty unless the reader was asked to load images
};

// A reference pose (the simulator's ground truth, or a Carmen log's corrected pose);
// used for evaluation only, never by the mapper.
struct TruthRecord {
  double time_s = 0.0;
  Pose2 world_T_robot;
};

using Record = std::variant<OdomRecord, LaserRecord, StereoRecord, TruthRecord>;

double RecordTime(const Record& record);
void SetRecordTime(Record* record, double time_s);

}  // namespace omninav
