#include "omninav/io/carmen_reader.h"

#include <cmath>
#include <filesystem>

#include "line_reader.h"
#include "omninav/core/errors.h"
#include "record_clock.h"
#include "tokenize.h"

namespace omninav::io {
namespace {

void NeedFields(const std::vector<std::string_view>& f, size_t n, const char* type) {
  if (f.size() < n) {
    throw BadRecord{std::string("truncated ") + type + " record: " + std::to_string(f.size()) +
                    " fields, expected " + std::to_string(n)};
  }
}

}  // namespace

CarmenReader::CarmenReader(const std::string& path, const ReadOptions& options)
    : path_(path), options_(options) {
  Open();
  clock_ = std::make_unique<RecordClock>(options_.clock);
  PlanClock();
}

CarmenReader::CarmenReader(const std::string& path, const ReadOptions& options, RawStamps)
    : path_(path), options_(options) {
  Open();
}

CarmenReader::~CarmenReader() = default;

void CarmenReader::Open() {
  sensors_.has_stereo = false;
  sensors_.lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  sensors_.lrf.range_max_m = options_.carmen_range_max_m.value_or(50.0);
  lines_ = std::make_unique<LineReader>(path_);
  while (!lrf_known_ && ReadRecordLine()) {
  }
  if (!lrf_known_) throw InputError(path_, "no FLASER or ROBOTLASER1 record: not a Carmen LRF log");
}

void CarmenReader::PlanClock() {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec)) return;  // read once: streaming rules
  ReadOptions first = options_;
  first.skip_bad = true;  // the second pass reports bad records
  CarmenReader raw(path_, first, RawStamps{});
  std::vector<StampEntry> stamps;
  while (auto r = raw.NextNumbered()) {
    // A scan's reference pose shares the scan's line and stamp: one entry, the LASER's.
    if (std::holds_alternative<TruthRecord>(r->record)) continue;
    stamps.push_back({r->line, static_cast<int>(r->record.index()), RecordTime(r->record)});
  }
  clock_->Plan(stamps);
}

std::vector<StreamClock> CarmenReader::clocks() const {
  return clock_ ? clock_->streams() : std::vector<StreamClock>{};
}

std::optional<CarmenReader::Numbered> CarmenReader::NextNumbered() {
  while (pending_.empty()) {
    if (!ReadRecordLine()) return std::nullopt;
  }
  Numbered r = std::move(pending_.front());
  pending_.pop_front();
  return r;
}

std::optional<Record> CarmenReader::Next() {
  while (auto r = NextNumbered()) {
    if (!clock_) return std::move(r->record);
    // A scan's TRUTH and LASER records share their line and its one time.
    if (r->line == timed_line_) {
      if (!timed_line_bad_) SetRecordTime(&r->record, timed_line_s_);
      if (!timed_line_bad_) return std::move(r->record);
      continue;
    }
    timed_line_ = r->line;
    timed_line_bad_ = false;
    try {
      const int stream = std::holds_alternative<OdomRecord>(r->record) ? kOdomStream : kLaserStream;
      timed_line_s_ = clock_->Time(r->line, stream, RecordTime(r->record));
      SetRecordTime(&r->record, timed_line_s_);
      return std::move(r->record);
    } catch (const BadRecord& bad) {  // the streaming rules only
      if (!options_.skip_bad) throw InputError(path_, r->line, bad.what);
      NoteSkipped(r->line, bad.what);
      timed_line_bad_ = true;
    }
  }
  return std::nullopt;
}

bool CarmenReader::ReadRecordLine() {
  std::string line;
  bool too_long = false;
  if (!lines_->ReadLine(&line, &too_long)) return false;
  try {
    if (too_long) throw BadRecord{"line longer than 1 MiB"};
    ParseLine(line);
  } catch (const BadRecord& bad) {
    if (!options_.skip_bad) throw InputError(path_, lines_->line_number(), bad.what);
    NoteSkipped(lines_->line_number(), bad.what);
  }
  return true;
}

void CarmenReader::AddScan(double t, std::vector<double> ranges, const Pose2& reference,
                           const Pose2& written) {
  if (static_cast<int>(ranges.size()) != sensors_.lrf.beams) {
    throw BadRecord{"wrong beam count " + std::to_string(ranges.size()) + ": the first scan had " +
                    std::to_string(sensors_.lrf.beams)};
  }
  const int line = lines_->line_number();
  pending_.push_back({line, TruthRecord{t, reference}});
  last_scan_reference_ = written;
  pending_.push_back({line, LaserRecord{t, std::move(ranges)}});
}

void CarmenReader::ParseLine(const std::string& line) {
  const std::vector<std::string_view> f = SplitFields(line);
  if (f.empty()) return;
  const std::string_view type = f[0];
  if (type == "PARAM") {
    if (f.size() < 3 || lrf_known_) return;
    double v = 0.0;
    if (f[1] == "robot_frontlaser_offset" && ParseDouble(f[2], &v)) sensors_.lrf.mount.x = v;
    if (f[1] == "robot_front_laser_max" && ParseDouble(f[2], &v) && v > 0.0 &&
        !options_.carmen_range_max_m) {
      // Readings at the maximum are "no return"; stay just below it.
      sensors_.lrf.range_max_m = v - 0.01;
    }
    return;
  }
  if (type == "ODOM") {
    NeedFields(f, 8, "ODOM");
    const double t = FieldNumber(f[7], "time", false);
    const Pose2 pose{FieldNumber(f[1], "x"), FieldNumber(f[2], "y"), FieldNumber(f[3], "theta")};
    const bool copies_scan_pose =
        last_scan_reference_ && std::fabs(pose.x - last_scan_reference_->x) < 1e-5 &&
        std::fabs(pose.y - last_scan_reference_->y) < 1e-5 &&
        std::fabs(NormalizeAngle(pose.theta - last_scan_reference_->theta)) < 1e-5;
    last_scan_reference_.reset();
    if (copies_scan_pose) {
      NoteDropped("ODOM records repeating the scan's corrected pose");
      return;
    }
    pending_.push_back({lines_->line_number(), OdomRecord{t, pose}});
    return;
  }
  if (type == "FLASER") {
    NeedFields(f, 2, "FLASER");
    const size_t n = FieldCount(f[1], "beam count");
    NeedFields(f, n + 9, "FLASER");
    std::vector<double> ranges(n);
    for (size_t i = 0; i < n; ++i) ranges[i] = FieldNumber(f[2 + i], "range", false);
    // The pose fields are the laser's (CARMEN's logger writes the laser's pose, then the
    // robot's odometry): the robot's is the laser's less the mount.
    const Pose2 world_T_laser{FieldNumber(f[2 + n], "x"), FieldNumber(f[3 + n], "y"),
                              FieldNumber(f[4 + n], "theta")};
    const double t = FieldNumber(f[8 + n], "time", false);
    if (!lrf_known_) {
      sensors_.lrf.beams = static_cast<int>(n);
      const double inc = (n == 180 || n == 181) ? M_PI / 180.0 : M_PI / static_cast<double>(n);
      sensors_.lrf.angle_min_rad = options_.carmen_angle_min_rad.value_or(-M_PI / 2.0);
      sensors_.lrf.angle_increment_rad = options_.carmen_angle_increment_rad.value_or(inc);
      lrf_known_ = true;
    }
    const Mount& m = sensors_.lrf.mount;
    AddScan(t, std::move(ranges), world_T_laser * Pose2(m.x, m.y, m.yaw).inverse(), world_T_laser);
    return;
  }
  if (type == "ROBOTLASER1") {
    // ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r_1..r_n
    //   m rem_1..rem_m laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv
    //   forward_safety side_safety turn_axis t host logger_t
    NeedFields(f, 9, "ROBOTLASER1");
    const size_t n = FieldCount(f[8], "beam count");
    NeedFields(f, 10 + n, "ROBOTLASER1");
    std::vector<double> ranges(n);
    for (size_t i = 0; i < n; ++i) ranges[i] = FieldNumber(f[9 + i], "range", false);
    const size_t m = FieldCount(f[9 + n], "remission count");
    const size_t base = 10 + n + m;
    NeedFields(f, base + 13, "ROBOTLASER1");
    const Pose2 reference{FieldNumber(f[base + 3], "robot x"), FieldNumber(f[base + 4], "robot y"),
                          FieldNumber(f[base + 5], "robot theta")};
    const double t = FieldNumber(f[base + 11], "time", false);
    if (!lrf_known_) {
      sensors_.lrf.beams = static_cast<int>(n);
      sensors_.lrf.angle_min_rad =
          options_.carmen_angle_min_rad.value_or(FieldNumber(f[2], "start angle"));
      sensors_.lrf.angle_increment_rad =
          options_.carmen_angle_increment_rad.value_or(FieldNumber(f[4], "angular resolution"));
      if (!options_.carmen_range_max_m) sensors_.lrf.range_max_m = FieldNumber(f[5], "max range");
      // The laser's pose relative to the robot, from the first record.
      const Pose2 world_T_laser{FieldNumber(f[base], "laser x"),
                                FieldNumber(f[base + 1], "laser y"),
                                FieldNumber(f[base + 2], "laser theta")};
      const Pose2 robot_T_laser = reference.inverse() * world_T_laser;
      sensors_.lrf.mount.x = robot_T_laser.x;
      sensors_.lrf.mount.y = robot_T_laser.y;
      sensors_.lrf.mount.yaw = robot_T_laser.theta;
      lrf_known_ = true;
    }
    AddScan(t, std::move(ranges), reference, reference);
    return;
  }
  // PARAM-like and other messages (NEFF, SYNC, TRUEPOS, RLASER, ...) are not used.
}

}  // namespace omninav::io
