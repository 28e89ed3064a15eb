#pragma once

#include <string>

#include "omninav/core/options.h"

namespace omninav::io {

// Reads a configuration YAML over the defaults of `Config`. Any subset of keys may be
// given; an unknown key, a wrong type or an out-of-range value throws InputError naming
// the key, the file and the line.
Config LoadConfig(const std::string& path);
Config ParseConfig(const std::string& yaml_text, const std::string& file_name);

// The same configuration written out in full (every effective value), as YAML that
// LoadConfig reads back to an equal Config.
std::string ConfigToYaml(const Config& config);

// The enums' names (visibility, method, odometry, stereo, the matcher's kind): NamesOf<E>()
// in core/enum_names.h.

}  // namespace omninav::io
