#pragma once

#include <memory>
#include <string>

#include "omninav/io/record_source.h"

namespace omninav::io {

class LineReader;
class RecordClock;

// Reads a log v1 directory (sensors.yaml + log.tsv, docs/formats.md) record by record.
//
// A record is bad when its line is truncated or has extra fields, a number does not
// parse, a time or pose is not finite, a LASER scan has another beam count than
// sensors.yaml, or a STEREO path leaves the log directory or its PNG is missing or of the
// wrong size or depth. A bad record throws InputError naming log.tsv, the line and the
// value, unless ReadOptions::skip_bad. Time stamps follow the clock rules of RecordSource.
class LogReader : public RecordSource {
 public:
  // Throws IoError when the directory or its files cannot be opened and InputError when
  // sensors.yaml is wrong.
  explicit LogReader(const std::string& log_dir, const ReadOptions& options = {});
  ~LogReader() override;

  const SensorConfig& sensors() const override { return sensors_; }
  std::optional<Record> Next() override;
  std::string format() const override { return "log v1"; }
  const std::string& path() const override { return dir_; }
  std::vector<StreamClock> clocks() const override;

 private:
  struct RawStamps {};
  // Reads the stamps as written, with no clock (the first pass of PlanClock()).
  LogReader(const std::string& log_dir, const ReadOptions& options, RawStamps);
  void Open();
  void PlanClock();
  Record ParseLine(const std::string& line);

  std::string dir_;
  std::string tsv_path_;
  ReadOptions options_;
  SensorConfig sensors_;
  std::unique_ptr<LineReader> lines_;
  std::unique_ptr<RecordClock> clock_;  // null in the first pass
};

}  // namespace omninav::io
