#pragma once

#include <string>

#include "omninav/io/record_source.h"

namespace omninav::io {

struct ConvertResult {
  std::string from_format;  // what was read: "log v1", "carmen", "ROS bag"
  std::string to_format;    // what was written: "ROS bag" or "log v1"
  long records = 0;
};

// `omninav convert`: every record of the log at `in` (any format OpenLog reads) written to
// `out` - a ROS 1 bag when `out` ends in ".bag" (io/bag.h: WriteBag), a log v1 directory
// otherwise. Whole or not at all; an existing `out` is replaced only with `overwrite`.
ConvertResult ConvertLog(const std::string& in, const ReadOptions& read, const std::string& out,
                         bool overwrite);

}  // namespace omninav::io
