#pragma once

#include <cstdint>
#include <string>
#include <utility>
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

// An 8-bit single-channel intensity image, row-major, row 0 at the top: one panoramic camera
// image of a stereo pair.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> data;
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

// One omnidirectional stereo frame: a disparity image (log v1 STEREO) or the panoramic image
// pair it is computed from (STEREO_PAIR); paths are relative to the log directory.
struct StereoRecord {
  StereoRecord() = default;
  StereoRecord(double t, std::string disparity_path, DisparityImage image = {})
      : time_s(t), path(std::move(disparity_path)), disparity(std::move(image)) {}

  double time_s = 0.0;
  std::string path;          // the disparity PNG, or the pair's lower (reference) image
  DisparityImage disparity;  // empty unless the reader loaded it, or matched the pair
  std::string upper_path;    // the pair's upper image; empty for a disparity image
  GrayImage lower, upper;    // the pair's images, when the reader loaded them

  bool is_pair() const { return !upper_path.empty(); }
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
