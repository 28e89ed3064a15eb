#include "omninav/io/tum.h"

#include <cmath>
#include <cstdio>

#include "omninav/io/atomic_output.h"

namespace omninav::io {

std::string FormatTum(const Trajectory& trajectory) {
  std::string out;
  char line[160];
  for (const StampedPose& sp : trajectory.poses()) {
    std::snprintf(line, sizeof(line), "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", sp.time_s, sp.pose.x,
                  sp.pose.y, std::sin(sp.pose.theta / 2), std::cos(sp.pose.theta / 2));
    out += line;
  }
  return out;
}

void WriteTum(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomic(path, FormatTum(trajectory));
}

}  // namespace omninav::io
