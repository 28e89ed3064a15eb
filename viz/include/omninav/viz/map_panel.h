#pragma once

#include <string>

#include "omninav/core/trajectory.h"
#include "omninav/mapping/map_builder.h"

namespace omninav::viz {

// The paper's Fig. 11 row as a PNG: stereo probability | LRF probability | free-space map,
// brighter = more likely occupied in the probability panels (never observed = mid grey),
// white = free in the free-space map, with the robot as a triangle and, when given, the
// trajectory drawn on the free-space map. `scale` pixels per cell. Throws IoError.
void WritePanel(const std::string& png_path, const mapping::MapBuilder& map,
                const mapping::CellBox& block, const Pose2& world_T_robot,
                const Trajectory* trajectory = nullptr, int scale = 2);

}  // namespace omninav::viz
