#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/pose2.h"

namespace omninav::sim {

// A vertical prism standing in the world: a box (rectangle footprint, rotated by yaw) or a
// cylinder, occupying heights [z_min, z_max]. Textureless surfaces give no stereo match.
struct WorldObject {
  enum class Type { kBox, kCylinder };
  Type type = Type::kBox;
  Eigen::Vector2d center{0.0, 0.0};  // m, world frame
  Eigen::Vector2d size{1.0, 1.0};    // m, box only: extent along its own x and y
  double radius_m = 0.5;             // cylinder only
  double yaw_rad = 0.0;              // box only
  double z_min_m = 0.0;
  double z_max_m = 1.0;
  bool textured = true;
  // `texture: repetitive`: horizontal stripes (8 cm) that repeat along the stereo's vertical
  // epipolar lines and invite wrong matches (rendered images only; the disparity model treats
  // the object as textured).
  bool repetitive = false;
  // What the LRF makes of it: `lrf: false` (a glass panel) lets its beams through;
  // `lrf_return` (a black surface) is the share of beams meeting it that return.
  bool lrf_visible = true;
  double lrf_return = 1.0;
  int source_line = 0;  // line of the world file, for messages
};

// A rectangle of the floor (world YAML `floor:`): `textured: false` (the default) is plain
// floor, a uniform surface the stereo matcher finds nothing on (a polished or single-colour
// patch).
struct FloorRegion {
  Eigen::Vector2d center{0.0, 0.0};
  Eigen::Vector2d size{1.0, 1.0};  // along its own x and y, rotated by yaw
  double yaw_rad = 0.0;
  bool textured = false;
  int source_line = 0;
  bool Contains(const Eigen::Vector2d& p) const;
};

// A person walking (world YAML `walkers:`, issue 17): a cylinder that walks its path at a
// constant speed, there and back again (or round, when `loop`), pausing at each end; it
// stands at the path's start until `start_s`. Every sensor sees it; the ground-truth map,
// which is the static world, does not.
struct Walker {
  std::vector<Eigen::Vector2d> path;  // at least two waypoints
  double speed_mps = 1.0;
  double pause_s = 0.0;
  double start_s = 0.0;
  bool loop = false;  // from the last waypoint back to the first, and round again
  double radius_m = 0.25;
  double height_m = 1.7;
  int source_line = 0;
  // Where its centre is at time t.
  Eigen::Vector2d At(double t) const;
};

// A simulated environment (world YAML, docs/formats.md). The floor z = 0 is implicit and
// textured, but where a floor region says otherwise.
struct World {
  std::string name;
  std::string file;  // the world file it was read from (empty when built in code), for messages
  std::vector<WorldObject> objects;
  std::vector<FloorRegion> floor;
  std::vector<Walker> walkers;
  Pose2 start;                          // world_T_robot at t = 0
  std::optional<Eigen::Vector2d> goal;  // for navigation
  std::vector<Eigen::Vector2d> path;    // waypoints followed when recording a log
  double look_around_rad = 0.0;         // robot.look_around: turn on the spot this much first

  // Axis-aligned bounds of every footprint, the start, the path and the goal.
  void Bounds(Eigen::Vector2d* min_xy, Eigen::Vector2d* max_xy) const;
};

// The corners of a box footprint, counter-clockwise.
std::vector<Eigen::Vector2d> BoxCorners(const WorldObject& box);

}  // namespace omninav::sim
