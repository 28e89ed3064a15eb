#pragma once

// Internal to omninav::io: the readers' clock (omninav/io/log_clock.h, docs/formats.md
// "Clocks"). A reader that can read its file twice collects every record's raw stamp in a
// first pass and hands them to Plan(); the times of the second pass then come from the
// plan. A reader of a stream that can be read only once (a FIFO, stdin) uses the
// streaming rules alone.

#include <optional>
#include <vector>

#include "omninav/io/log_clock.h"

namespace omninav::io {

// Stream ids are the index of the record type in omninav::Record.
constexpr int kOdomStream = 0;
constexpr int kLaserStream = 1;
constexpr int kStreamCount = 4;

// One record's raw stamp, as read in the first pass.
struct StampEntry {
  int line = 0;    // line in the file (increasing)
  int stream = 0;  // kOdomStream ... TRUTH
  double stamp = 0.0;
};

// True when a stamp can be a time: finite, not subnormal, not negative and below the
// unsigned 32-bit wrap (2^32 s, the year 2106).
bool IsUsableStamp(double stamp);

class RecordClock {
 public:
  explicit RecordClock(const ClockOptions& options);

  // Plans the times of every record from all the stamps of the file, in file order.
  void Plan(const std::vector<StampEntry>& entries);
  bool planned() const { return planned_; }

  // The time of the record on `line` (lines asked in increasing order). Planned: the
  // planned time. Otherwise the streaming rules: a stamp a little earlier than the record
  // before is held at its time; an unusable stamp, or one earlier by more than the
  // tolerance, throws BadRecord.
  double Time(int line, int stream, double stamp);

  // The streams that had records, in stream order.
  std::vector<StreamClock> streams() const;

 private:
  double StreamingTime(int stream, double stamp);

  ClockOptions options_;
  bool planned_ = false;
  std::vector<int> lines_;  // planned: the lines and their times, in file order
  std::vector<double> times_;
  size_t cursor_ = 0;
  StreamClock clocks_[kStreamCount];
  double last_time_s_ = -1e300;  // streaming: the last time handed out
};

}  // namespace omninav::io
