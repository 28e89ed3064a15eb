#pragma once

// Internal to omninav::io: one log v1 record line (docs/formats.md), for the log reader and
// the live input. Throws BadRecord (tokenize.h) for a bad line and InputError / IoError for
// a bad PNG behind a STEREO record.

#include <string>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"

namespace omninav::io {

// `dir`: where STEREO paths are relative to; PNGs are read when `load_images`.
Record ParseRecordLine(const std::string& line, const SensorConfig& sensors, const std::string& dir,
                       bool load_images);

}  // namespace omninav::io
