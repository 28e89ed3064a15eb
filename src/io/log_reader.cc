#include "omninav/io/log_reader.h"

#include "record_line.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "line_reader.h"
#include "omninav/core/errors.h"
#include "omninav/io/disparity_png.h"
#include "omninav/io/sensor_config_io.h"
#include "record_clock.h"
#include "tokenize.h"

namespace fs = std::filesystem;

namespace omninav::io {
namespace {

void ExpectFields(const std::vector<std::string_view>& f, size_t n, const char* usage) {
  if (f.size() < n) {
    throw BadRecord{"truncated record: " + std::to_string(f.size()) + " fields, expected " +
                    std::to_string(n) + " (" + usage + ")"};
  }
  if (f.size() > n) {
    throw BadRecord{"extra fields: " + std::to_string(f.size()) + " fields, expected " +
                    std::to_string(n) + " (" + usage + ")"};
  }
}

Pose2 PoseFields(const std::vector<std::string_view>& f) {
  return {FieldNumber(f[2], "x"), FieldNumber(f[3], "y"), FieldNumber(f[4], "theta")};
}

// A relative path that stays inside the log directory.
bool IsSafeRelativePath(const std::string& p) {
  if (p.empty() || p[0] == '/') return false;
  for (const auto& part : fs::path(p)) {
    if (part == "..") return false;
  }
  return true;
}

// The stereo record's kind must be the one sensors.yaml's `stereo.input` announces.
void CheckStereoKind(const SensorConfig& sensors, bool pair) {
  if (!sensors.has_stereo) {
    throw BadRecord{std::string(pair ? "STEREO_PAIR" : "STEREO") +
                    " record but sensors.yaml has no stereo"};
  }
  const bool images = sensors.stereo.input == StereoInput::kImages;
  if (pair && !images) {
    throw BadRecord{"STEREO_PAIR record but sensors.yaml's stereo input is disparity"};
  }
  if (!pair && images) throw BadRecord{"STEREO record but sensors.yaml's stereo input is images"};
}

// `STEREO_PAIR t lower upper`: two 8-bit PNGs of the same size, an integer multiple of the
// panorama's.
StereoRecord ParsePair(const std::vector<std::string_view>& f, double t,
                       const SensorConfig& sensors, const std::string& dir, bool load_images) {
  ExpectFields(f, 4, "STEREO_PAIR t lower upper");
  CheckStereoKind(sensors, true);
  StereoRecord st(t, std::string(f[2]));
  st.upper_path = std::string(f[3]);
  for (const std::string* p : {&st.path, &st.upper_path}) {
    if (!IsSafeRelativePath(*p)) throw BadRecord{"path '" + *p + "' leaves the log directory"};
  }
  if (!load_images) return st;
  st.lower = ReadGrayPng((fs::path(dir) / st.path).string());
  st.upper = ReadGrayPng((fs::path(dir) / st.upper_path).string());
  const StereoConfig& c = sensors.stereo;
  const int scale = st.lower.width / c.width;
  if (scale < 1 || st.lower.width != scale * c.width || st.lower.height != scale * c.height) {
    throw BadRecord{"image " + st.path + " is " + std::to_string(st.lower.width) + "x" +
                    std::to_string(st.lower.height) + " pixels: not a whole multiple of the " +
                    std::to_string(c.width) + "x" + std::to_string(c.height) +
                    " panorama (sensors.yaml)"};
  }
  if (st.upper.width != st.lower.width || st.upper.height != st.lower.height) {
    throw BadRecord{"the pair's images differ in size: " + std::to_string(st.lower.width) + "x" +
                    std::to_string(st.lower.height) + " and " + std::to_string(st.upper.width) +
                    "x" + std::to_string(st.upper.height)};
  }
  return st;
}

}  // namespace

LogReader::LogReader(const std::string& log_dir, const ReadOptions& options)
    : dir_(log_dir), options_(options) {
  Open();
  clock_ = std::make_unique<RecordClock>(options_.clock);
  PlanClock();
}

LogReader::LogReader(const std::string& log_dir, const ReadOptions& options, RawStamps)
    : dir_(log_dir), options_(options) {
  Open();
}

void LogReader::PlanClock() {
  std::error_code ec;
  if (!fs::is_regular_file(tsv_path_, ec)) return;  // a FIFO is read once: streaming rules
  ReadOptions first = options_;
  first.skip_bad = true;  // the second pass reports bad records
  first.load_images = false;
  LogReader raw(dir_, first, RawStamps{});
  std::vector<StampEntry> stamps;
  while (auto r = raw.Next()) {
    stamps.push_back({raw.lines_->line_number(), static_cast<int>(r->index()), RecordTime(*r)});
  }
  clock_->Plan(stamps);
}

std::vector<StreamClock> LogReader::clocks() const {
  return clock_ ? clock_->streams() : std::vector<StreamClock>{};
}

void LogReader::Open() {
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) throw IoError(dir_, "is not a log directory");
  const std::string sensors_path = (fs::path(dir_) / "sensors.yaml").string();
  if (!fs::exists(sensors_path, ec)) throw IoError(sensors_path, "missing (every log v1 has one)");
  sensors_ = LoadSensorConfig(sensors_path);
  tsv_path_ = (fs::path(dir_) / "log.tsv").string();
  if (!fs::exists(tsv_path_, ec)) throw IoError(tsv_path_, "missing (every log v1 has one)");
  lines_ = std::make_unique<LineReader>(tsv_path_);
}

LogReader::~LogReader() = default;

std::optional<Record> LogReader::Next() {
  std::string line;
  bool too_long = false;
  while (lines_->ReadLine(&line, &too_long)) {
    try {
      if (too_long) throw BadRecord{"line longer than 1 MiB"};
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      Record r = ParseLine(line);
      if (auto* st = std::get_if<StereoRecord>(&r);
          st && st->is_pair() && options_.load_images && options_.match_pairs) {
        options_.match_pairs(sensors_.stereo, st);
      }
      if (clock_) {
        SetRecordTime(
            &r, clock_->Time(lines_->line_number(), static_cast<int>(r.index()), RecordTime(r)));
      }
      return r;
    } catch (const BadRecord& bad) {
      if (!options_.skip_bad) throw InputError(tsv_path_, lines_->line_number(), bad.what);
      NoteSkipped(lines_->line_number(), bad.what);
    } catch (const InputError& e) {  // a bad PNG behind a STEREO or STEREO_PAIR record
      if (!options_.skip_bad) {
        throw InputError(tsv_path_, lines_->line_number(), std::string("STEREO: ") + e.what());
      }
      NoteSkipped(lines_->line_number(), e.what());
    } catch (const IoError& e) {
      if (!options_.skip_bad) {
        throw InputError(tsv_path_, lines_->line_number(), std::string("STEREO: ") + e.what());
      }
      NoteSkipped(lines_->line_number(), e.what());
    }
  }
  return std::nullopt;
}

Record ParseRecordLine(const std::string& line, const SensorConfig& sensors, const std::string& dir,
                       bool load_images) {
  const std::vector<std::string_view> f = SplitFields(line);
  if (f.empty()) throw BadRecord{"empty record"};
  const std::string_view type = f[0];
  if (f.size() < 2) throw BadRecord{"truncated record: no time after " + Quoted(type)};
  // A stamp is any number; whether it is a usable time is the clock's business.
  const double t = FieldNumber(f[1], "time", false);
  if (type == "ODOM") {
    ExpectFields(f, 5, "ODOM t x y theta");
    return OdomRecord{t, PoseFields(f)};
  }
  if (type == "TRUTH") {
    ExpectFields(f, 5, "TRUTH t x y theta");
    return TruthRecord{t, PoseFields(f)};
  }
  if (type == "LASER") {
    if (f.size() < 3) throw BadRecord{"truncated record: no beam count (LASER t n r_1 ... r_n)"};
    long n = 0;
    if (!ParseCount(f[2], &n)) {
      throw BadRecord{"beam count " + Quoted(f[2]) + " is not a whole number"};
    }
    if (n != sensors.lrf.beams) {
      throw BadRecord{"wrong beam count " + std::to_string(n) + ": sensors.yaml says " +
                      std::to_string(sensors.lrf.beams)};
    }
    ExpectFields(f, static_cast<size_t>(n) + 3, "LASER t n r_1 ... r_n");
    LaserRecord scan{t, {}};
    scan.ranges_m.reserve(n);
    // NaN and inf are valid readings here: they mean "no return" (docs/formats.md).
    for (long i = 0; i < n; ++i) scan.ranges_m.push_back(FieldNumber(f[3 + i], "range", false));
    return scan;
  }
  if (type == "STEREO_PAIR") return ParsePair(f, t, sensors, dir, load_images);
  if (type == "STEREO") {
    ExpectFields(f, 3, "STEREO t path");
    StereoRecord st{t, std::string(f[2]), {}};
    CheckStereoKind(sensors, false);
    if (!IsSafeRelativePath(st.path)) {
      throw BadRecord{"path '" + st.path + "' leaves the log directory"};
    }
    if (load_images) {
      st.disparity = ReadDisparityPng((fs::path(dir) / st.path).string(), sensors.stereo.width,
                                      sensors.stereo.height);
    }
    return st;
  }
  throw BadRecord{"unknown record type " + Quoted(type)};
}

Record LogReader::ParseLine(const std::string& line) {
  return ParseRecordLine(line, sensors_, dir_, options_.load_images);
}

}  // namespace omninav::io
