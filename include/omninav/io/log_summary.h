#pragma once

#include <string>
#include <vector>

#include "omninav/io/record_source.h"

namespace omninav::io {

struct StreamSummary {
  std::string type;  // ODOM, LASER, STEREO, TRUTH
  long count = 0;
  double first_time_s = 0.0;
  double last_time_s = 0.0;
  std::string clock = "in order";  // what the reader did with its stamps (StreamClock::Describe)
  double rate_hz() const;          // mean rate over the stream's own span; 0 with fewer than 2
};

// What a log holds, for `omninav info`.
struct LogSummary {
  std::string path;
  std::string format;
  SensorConfig sensors;
  std::vector<StreamSummary> streams;  // ODOM, LASER, STEREO, TRUTH, in that order
  std::vector<StreamClock> clocks;     // the readers' clock notes, for the streams with records
  std::vector<TopicSummary> topics;    // a bag's topics (all of them, read or not)
  double duration_s = 0.0;             // first to last record
  bool has_truth = false;
  double truth_length_m = 0.0;  // distance travelled by the reference trajectory
  int skipped = 0;
  int dropped = 0;
  std::string dropped_reason;
  std::vector<SkippedRecord> skipped_examples;
  long stereo_matched_pixels = 0;  // over all frames, when images were loaded
  long stereo_pixels = 0;
};

// Reads the whole source once.
LogSummary SummarizeLog(RecordSource& source);
// The human-readable text that `omninav info` prints.
std::string FormatLogSummary(const LogSummary& summary);

}  // namespace omninav::io
