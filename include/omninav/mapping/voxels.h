#pragma once

#include <octomap/octomap_types.h>

#include <cmath>

namespace omninav::mapping {

// Calls f(point3d) with the centre of every voxel of edge `resolution` that an OcTree leaf
// at `centre` with edge `size` stands for: one for a leaf at full depth, (size / res)^3 for a
// pruned one.
template <typename F>
void ForEachVoxel(const octomap::point3d& centre, double size, double resolution, F&& f) {
  const int n = static_cast<int>(std::lround(size / resolution));
  const double h = size / 2;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int k = 0; k < n; ++k) {
        f(octomap::point3d(static_cast<float>(centre.x() - h + (a + 0.5) * resolution),
                           static_cast<float>(centre.y() - h + (b + 0.5) * resolution),
                           static_cast<float>(centre.z() - h + (k + 0.5) * resolution)));
      }
}

}  // namespace omninav::mapping
