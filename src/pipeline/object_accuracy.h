#pragma once

#include <string>
#include <vector>

#include "omninav/mapping/map_builder.h"
#include "omninav/sim/world.h"

namespace omninav::pipeline {

// The false-free figure broken down by the simulated world's objects: of the truth map's
// cells an object occupies (its footprint overlaps the cell, its heights meet the robot's),
// how many either layer observed and how many the free-space map calls free. A glass panel
// or a dark chair erased from the map shows here by name of its world-file line.
struct ObjectFreed {
  int index = 0;        // in the world's object list
  int source_line = 0;  // of the world file
  const sim::WorldObject* object = nullptr;
  int observed = 0;
  int free = 0;
};

// Every object with at least one free cell, most free cells first.
std::vector<ObjectFreed> ObjectsFreed(const sim::World& world, const mapping::MapBuilder& map,
                                      double robot_height_m, double z_low_m = 0.02);

// "box (3.40, 2.60) z 0.42-0.46, world line 41: 2 of 64 cells free".
std::string Describe(const ObjectFreed& o);

}  // namespace omninav::pipeline
