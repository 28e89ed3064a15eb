#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/io/log_clock.h"

namespace omninav::io {

struct ReadOptions {
  // false: the first bad record throws InputError (file, line, what is wrong).
  // true: a bad record is skipped, counted and kept in skipped() (the first 100).
  bool skip_bad = false;
  // Load and check each STEREO record's PNG, or a STEREO_PAIR record's two (a missing or wrong
  // PNG is then a bad record).
  bool load_images = true;
  // Turns a loaded STEREO_PAIR record's images into its disparity for the log's stereo
  // (the configured matcher: pipeline::ReadOptionsFor); an InputError it throws makes the
  // record bad. Unset: a pair's disparity stays empty.
  std::function<void(const StereoConfig&, StereoRecord*)> match_pairs;
  // Carmen logs only: the LRF's bearings, when the default convention does not fit
  // (FLASER n: 180 degrees starting at -90 degrees).
  std::optional<double> carmen_angle_min_rad;
  std::optional<double> carmen_angle_increment_rad;
  std::optional<double> carmen_range_max_m;
  // Time stamps: what is held, repaired or rebuilt (configuration `input.clock`).
  ClockOptions clock;
  // ROS bags: topics and frames (configuration `ros`), and the sensors.yaml to use
  // (empty: the one beside the bag).
  RosOptions ros;
  std::string sensors_path;
};

// One topic of a bag, for `omninav info`.
struct TopicSummary {
  std::string name, type;
  long count = 0;
  double rate_hz = 0.0;  // mean over the topic's own span
};

struct SkippedRecord {
  int line = 0;
  std::string reason;
};

// A stream of sensor records in file order with non-decreasing times, read with constant
// memory in the log's length (but for one time stamp per record, when the clock is
// planned). Implemented by the log v1 reader and the Carmen reader.
//
// Clocks (docs/formats.md "Clocks"): the order of the records in the file is what the robot
// wrote and is taken as the truth; the stamps are evidence. A reader of a regular file
// reads every stamp first and plans the times: a stamp a little earlier than the record
// before it is held at that record's time, an unusable stamp (not finite, denormal,
// negative, wrapped, or equal to every other of its stream) is replaced from its stream's
// neighbours, a stream without a clock takes its times from the record order, and a log
// without any clock is rebuilt at ClockOptions::nominal_rate_hz. A FIFO or pipe is read
// once: there a small backwards step is held and an unusable stamp is a bad record.
class RecordSource {
 public:
  virtual ~RecordSource() = default;

  // What the log says about its sensors (for Carmen logs: derived from the first scan).
  virtual const SensorConfig& sensors() const = 0;
  // The next record, or std::nullopt at the end of the log.
  virtual std::optional<Record> Next() = 0;
  // "log v1" or "carmen".
  virtual std::string format() const = 0;
  // The path that was opened.
  virtual const std::string& path() const = 0;
  // What the reader did with each stream's clock (the streams that had records; after a
  // first pass over a regular file, complete from the start).
  virtual std::vector<StreamClock> clocks() const = 0;
  // A container's topics (bags); empty for the line formats.
  virtual std::vector<TopicSummary> topics() const { return {}; }

  int skipped_count() const { return skipped_count_; }
  const std::vector<SkippedRecord>& skipped() const { return skipped_; }
  // Records the format says to pass over (not errors), e.g. the pose copies of corrected
  // Carmen logs; `dropped_reason()` says what they are.
  int dropped_count() const { return dropped_count_; }
  const std::string& dropped_reason() const { return dropped_reason_; }

 protected:
  void NoteSkipped(int line, const std::string& reason);
  void NoteDropped(const std::string& reason);

 private:
  int skipped_count_ = 0;
  std::vector<SkippedRecord> skipped_;
  int dropped_count_ = 0;
  std::string dropped_reason_;
};

// Opens a log v1 directory, a ROS 1 bag (.bag, io/bag.h) or a Carmen log file (.log, .clf,
// optionally .gz), by what `path` is. Throws IoError when it cannot be opened and InputError when
// it is neither.
std::unique_ptr<RecordSource> OpenLog(const std::string& path, const ReadOptions& options = {});

}  // namespace omninav::io
