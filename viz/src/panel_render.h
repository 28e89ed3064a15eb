#pragma once

// Internal to omninav::viz: the Fig. 11 row as an OpenCV image, for the panel PNG and the
// live view.

#include <opencv2/core.hpp>
#include <vector>

#include "omninav/core/trajectory.h"
#include "omninav/mapping/map_builder.h"

namespace omninav::viz {

// `path` (world points) and `goal` are drawn on every panel when given.
cv::Mat RenderPanel(const mapping::MapBuilder& map, const mapping::CellBox& block,
                    const Pose2& world_T_robot, const Trajectory* trajectory, int scale,
                    const std::vector<Eigen::Vector2d>* path, const Eigen::Vector2d* goal);

}  // namespace omninav::viz
