#pragma once

#include <string>

#include "omninav/core/trajectory.h"

namespace omninav::io {

// A trajectory in the TUM format that trajectory tools (evo, the TUM RGB-D tools) read: one
// line per pose, "t x y z qx qy qz qw", z = 0 and the yaw as a quaternion about z.
std::string FormatTum(const Trajectory& trajectory);

// Writes FormatTum atomically. Throws IoError.
void WriteTum(const std::string& path, const Trajectory& trajectory);

}  // namespace omninav::io
