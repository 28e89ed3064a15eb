#pragma once

#include <string>

#include "omninav/core/trajectory.h"
#include "omninav/io/map_server.h"
#include "omninav/mapping/map_builder.h"

namespace omninav::mapping {

// Layer pictures of a block of the map in the map_server convention (row 0 = top):
// free-space map 254 free / 0 occupied / 205 never observed; probability layers
// 254 * (1 - P), 205 where the sensor never observed the cell.
io::GrayMap FreeSpaceImage(const MapBuilder& map, const CellBox& block);
io::GrayMap StereoImage(const MapBuilder& map, const CellBox& block);
io::GrayMap LrfImage(const MapBuilder& map, const CellBox& block);

// The block to export: every cell ever written, or nothing.
CellBox ExportBounds(const MapBuilder& map);

// Writes the OcTree as an OctoMap binary file (.bt), atomically. Calls nothing on `map`
// but reading: call map.Finish() first. Throws IoError.
void WriteOctree(const MapBuilder& map, const std::string& path);
// Writes the occupied voxel centres of the OcTree (the accumulated obstacle cloud, world
// frame) as a binary compressed PCD, atomically. Throws IoError.
void WriteObstacleCloud(const MapBuilder& map, const std::string& path);
// Writes one stereo frame's reprojected cloud (every matched pixel, Sec. II-A) in the world
// frame at robot pose world_T_robot as a binary compressed PCD, atomically. Throws IoError.
void WriteFrameCloud(const SensorConfig& sensors, const DisparityImage& image,
                     const Pose2& world_T_robot, const std::string& path);
// Writes <dir>/freespace, stereo and lrf .pgm/.yaml (map_server) and height_mean.png + .yaml
// (16-bit, millimetres; 0 = no height observed) for `block`; without stereo (an LRF-only
// log) only freespace and lrf. Throws IoError.
void WriteLayers(const MapBuilder& map, const CellBox& block, const std::string& dir);

}  // namespace omninav::mapping
