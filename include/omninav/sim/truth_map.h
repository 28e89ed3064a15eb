#pragma once

#include "omninav/io/map_server.h"
#include "omninav/sim/world.h"

namespace omninav::sim {

// The ground-truth occupancy of a world as a map_server image: a cell is occupied (0)
// when any object's footprint overlaps its square and the object's height range meets
// [z_low_m, robot_height_m] (so a table top below the robot's height blocks it and a shelf
// above does not); every other cell is free (254). The map covers the world's bounds plus
// `margin_m`, on a grid aligned with multiples of the resolution.
io::GrayMap RenderTruthOccupancy(const World& world, double robot_height_m, double resolution_m,
                                 double margin_m = 1.0, double z_low_m = 0.02);

// Whether an object's footprint overlaps the axis-aligned square [lo, hi].
bool FootprintOverlapsSquare(const WorldObject& object, const Eigen::Vector2d& lo,
                             const Eigen::Vector2d& hi);

}  // namespace omninav::sim
