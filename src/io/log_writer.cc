#include "omninav/io/log_writer.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/disparity_png.h"
#include "omninav/io/sensor_config_io.h"

namespace fs = std::filesystem;

namespace omninav::io {

LogWriter::LogWriter(const std::string& dir, const SensorConfig& sensors)
    : dir_(dir), pairs_(sensors.has_stereo && sensors.stereo.input == StereoInput::kImages) {
  WriteFileAtomic((fs::path(dir) / "sensors.yaml").string(), SensorConfigToYaml(sensors));
  if (sensors.has_stereo) {
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "stereo", ec);
    if (ec) throw IoError((fs::path(dir) / "stereo").string(), "cannot create: " + ec.message());
  }
  tsv_path_ = (fs::path(dir) / "log.tsv").string();
  tsv_ = std::fopen(tsv_path_.c_str(), "wb");
  if (tsv_ == nullptr) throw IoError(tsv_path_, std::string("cannot write: ") + strerror(errno));
  Line("# omninav log v1 (docs/formats.md)");
}

LogWriter::~LogWriter() {
  if (tsv_ != nullptr) std::fclose(tsv_);
}

void LogWriter::Line(const std::string& text) {
  if (tsv_ == nullptr) throw IoError(tsv_path_, "write after Close()");
  if (std::fputs(text.c_str(), tsv_) < 0 || std::fputc('\n', tsv_) == EOF) {
    throw IoError(tsv_path_, "write failed (disk full?)");
  }
}

void LogWriter::Comment(const std::string& text) { Line("# " + text); }

void LogWriter::Write(const OdomRecord& r) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "ODOM %.6f %.6f %.6f %.6f", r.time_s, r.odom_T_robot.x,
                r.odom_T_robot.y, r.odom_T_robot.theta);
  Line(buf);
}

void LogWriter::Write(const TruthRecord& r) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "TRUTH %.6f %.6f %.6f %.6f", r.time_s, r.world_T_robot.x,
                r.world_T_robot.y, r.world_T_robot.theta);
  Line(buf);
}

void LogWriter::Write(const LaserRecord& r) {
  std::string text;
  text.reserve(16 + r.ranges_m.size() * 8);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "LASER %.6f %zu", r.time_s, r.ranges_m.size());
  text += buf;
  for (double range : r.ranges_m) {
    std::snprintf(buf, sizeof(buf), " %.4f", range);
    text += buf;
  }
  Line(text);
}

void LogWriter::Write(const StereoRecord& r) {
  char buf[160];
  if (pairs_) {
    if (r.lower.data.empty() || r.upper.data.empty()) {
      throw IoError(tsv_path_, "a STEREO_PAIR record without its images");
    }
    char lower[64], upper[64];
    std::snprintf(lower, sizeof(lower), "stereo/%06d_lower.png", stereo_frames_);
    std::snprintf(upper, sizeof(upper), "stereo/%06d_upper.png", stereo_frames_);
    WriteGrayPng((fs::path(dir_) / lower).string(), r.lower);
    WriteGrayPng((fs::path(dir_) / upper).string(), r.upper);
    std::snprintf(buf, sizeof(buf), "STEREO_PAIR %.6f %s %s", r.time_s, lower, upper);
  } else {
    char name[64];
    std::snprintf(name, sizeof(name), "stereo/%06d.png", stereo_frames_);
    WriteDisparityPng((fs::path(dir_) / name).string(), r.disparity);
    std::snprintf(buf, sizeof(buf), "STEREO %.6f %s", r.time_s, name);
  }
  ++stereo_frames_;
  Line(buf);
}

void LogWriter::Write(const Record& r) {
  std::visit([this](const auto& rec) { Write(rec); }, r);
}

void LogWriter::Close() {
  if (tsv_ == nullptr) return;
  const bool ok = std::fflush(tsv_) == 0;
  const bool closed = std::fclose(tsv_) == 0;
  tsv_ = nullptr;
  if (!ok || !closed) throw IoError(tsv_path_, "write failed (disk full?)");
}

}  // namespace omninav::io
