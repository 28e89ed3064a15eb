#pragma once

#include <string>

#include "omninav/sim/world.h"

namespace omninav::sim {

// Reads a world YAML. An unknown key, a wrong type or a degenerate object (zero size or
// radius, empty height range) throws InputError naming the key, the file and the line.
World LoadWorld(const std::string& path);
World ParseWorld(const std::string& yaml_text, const std::string& file_name);

}  // namespace omninav::sim
