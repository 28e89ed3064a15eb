#pragma once

#include <istream>
#include <memory>
#include <optional>
#include <string>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/io/log_clock.h"

namespace omninav::io {

class RecordClock;

// The live input of `omninav navigate --input` (docs/formats.md, "Live protocol"): log v1
// record lines as they arrive on a stream. A STEREO record names its PNG by a path relative
// to `base_dir`, or carries it inline as "base64:<data>". Blank lines and '#' comments are
// skipped. A bad line throws InputError naming `name` (e.g. "stdin"), the line and the value.
// Time stamps follow the streaming clock rules (RecordSource): a stamp a little earlier than
// the record before is held at its time; an unusable one is a bad line.
class LiveInput {
 public:
  LiveInput(std::istream& in, const SensorConfig& sensors, std::string base_dir, std::string name,
            const ClockOptions& clock = {});
  ~LiveInput();

  // The next record, blocking until a whole line has arrived; std::nullopt at the end.
  std::optional<Record> Next();
  int line_number() const { return line_; }

 private:
  std::istream& in_;
  SensorConfig sensors_;
  std::string base_dir_;
  std::string name_;
  int line_ = 0;
  std::unique_ptr<RecordClock> clock_;
};

// Standard base64 (RFC 4648, '=' padding, no line breaks); std::nullopt on a bad character
// or length.
std::optional<std::string> DecodeBase64(const std::string& text);
std::string EncodeBase64(const std::string& bytes);

}  // namespace omninav::io
