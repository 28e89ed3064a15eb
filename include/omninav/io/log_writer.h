#pragma once

#include <cstdio>
#include <string>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"

namespace omninav::io {

// Writes a log v1 into an existing, empty directory (normally a StagedDirectory, so that
// a log appears whole or not at all): sensors.yaml, log.tsv and stereo/NNNNNN.png.
// Records must be written in time order. Throws IoError when a write fails.
class LogWriter {
 public:
  LogWriter(const std::string& dir, const SensorConfig& sensors);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  void Write(const OdomRecord& r);
  void Write(const LaserRecord& r);
  // Writes the PNG of r.disparity and a STEREO line naming it, or, when the sensors' stereo
  // input is images, the PNGs of r.lower and r.upper and a STEREO_PAIR line; r's paths are
  // ignored.
  void Write(const StereoRecord& r);
  void Write(const TruthRecord& r);
  void Write(const Record& r);
  void Comment(const std::string& text);

  // Flushes and closes log.tsv; further writes are an error.
  void Close();
  int stereo_frames() const { return stereo_frames_; }

 private:
  void Line(const std::string& text);

  std::string dir_;
  std::string tsv_path_;
  FILE* tsv_ = nullptr;
  bool pairs_ = false;  // stereo frames are image pairs
  int stereo_frames_ = 0;
};

}  // namespace omninav::io
