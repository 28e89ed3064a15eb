#include "omninav/sim/world_io.h"

#include <cmath>

#include "io/yaml_reader.h"

namespace omninav::sim {
namespace {

using io::YamlMap;

Eigen::Vector2d Point(YamlMap& map, const std::string& key) {
  std::vector<double> v;
  map.GetVector(key, 2, &v);
  return {v[0], v[1]};
}

// A footprint's `size`, required, > 0 along both of its axes.
Eigen::Vector2d Size(YamlMap& map, const std::string& what) {
  map.Require("size");
  const Eigen::Vector2d size = Point(map, "size");
  if (!(size.x() > 0.0 && size.y() > 0.0)) {
    map.Fail("size", "a " + what + " needs a size > 0 on both axes");
  }
  return size;
}

WorldObject ReadObject(const YAML::Node& node, const std::string& file, int index) {
  YamlMap m(node, file, "objects[" + std::to_string(index) + "]");
  WorldObject o;
  o.source_line = m.line();
  m.Require("type");
  m.Require("center");
  std::string type;
  m.Get("type", &type);
  if (type == "box") {
    o.type = WorldObject::Type::kBox;
    o.size = Size(m, "box");
    m.Get("yaw", &o.yaw_rad);
  } else if (type == "cylinder") {
    o.type = WorldObject::Type::kCylinder;
    m.Require("radius");
    m.Get("radius", &o.radius_m);
    m.CheckPositive("radius", o.radius_m);
  } else {
    m.Fail("type", "'" + type + "' is not one of box, cylinder");
  }
  o.center = Point(m, "center");
  m.Require("z");
  std::vector<double> z;
  m.GetVector("z", 2, &z);
  o.z_min_m = z[0];
  o.z_max_m = z[1];
  if (!(o.z_max_m > o.z_min_m) || o.z_min_m < 0.0) {
    m.Fail("z", "the height range [z_min, z_max] must have 0 <= z_min < z_max");
  }
  m.Get("textured", &o.textured);
  std::string texture = "noise";
  m.Get("texture", &texture);
  if (texture != "noise" && texture != "repetitive") {
    m.Fail("texture", "'" + texture + "' is not one of noise, repetitive");
  }
  o.repetitive = texture == "repetitive";
  m.Get("lrf", &o.lrf_visible);
  m.Get("lrf_return", &o.lrf_return);
  m.CheckRange("lrf_return", o.lrf_return, 0.0, 1.0);
  m.Finish();
  return o;
}

FloorRegion ReadFloorRegion(const YAML::Node& node, const std::string& file, int index) {
  YamlMap m(node, file, "floor[" + std::to_string(index) + "]");
  FloorRegion r;
  r.source_line = m.line();
  m.Require("center");
  r.center = Point(m, "center");
  r.size = Size(m, "floor region");
  m.Get("yaw", &r.yaw_rad);
  m.Get("textured", &r.textured);
  m.Finish();
  return r;
}

// A list of [x, y] points under `key` of `map` (whose name is `where`), at least `min`.
std::vector<Eigen::Vector2d> Points(YamlMap& map, const std::string& key, const std::string& where,
                                    const std::string& file, size_t min) {
  YAML::Node list = map.Raw(key);
  if (!list.IsSequence() || list.size() < min) {
    map.Fail(key, min > 0
                      ? "expected a list of at least " + std::to_string(min) + " [x, y] waypoints"
                      : std::string("expected a list of [x, y] waypoints"));
  }
  std::vector<Eigen::Vector2d> points;
  int i = 0;
  for (const auto& p : list) {
    const std::string name = "'" + where + key + "[" + std::to_string(i++) + "]'";
    if (!p.IsSequence() || p.size() != 2) {
      throw InputError(file, p.Mark().line + 1, name + ": expected [x, y]");
    }
    try {
      const double x = p[0].as<double>();
      const double y = p[1].as<double>();
      if (!std::isfinite(x) || !std::isfinite(y)) throw YAML::Exception(p.Mark(), "nan");
      points.emplace_back(x, y);
    } catch (const YAML::Exception&) {
      throw InputError(file, p.Mark().line + 1, name + ": expected two numbers");
    }
  }
  return points;
}

Walker ReadWalker(const YAML::Node& node, const std::string& file, int index) {
  const std::string name = "walkers[" + std::to_string(index) + "]";
  YamlMap m(node, file, name);
  Walker w;
  w.source_line = m.line();
  m.Require("path");
  w.path = Points(m, "path", name + ".", file, 2);
  m.Get("speed", &w.speed_mps);
  m.CheckPositive("speed", w.speed_mps);
  m.Get("pause", &w.pause_s);
  m.CheckRange("pause", w.pause_s, 0.0, 1e6);
  m.Get("start", &w.start_s);
  m.CheckRange("start", w.start_s, 0.0, 1e6);
  m.Get("loop", &w.loop);
  m.Get("radius", &w.radius_m);
  m.CheckPositive("radius", w.radius_m);
  m.Get("height", &w.height_m);
  m.CheckPositive("height", w.height_m);
  m.Finish();
  return w;
}

World ReadWorld(const YAML::Node& root, const std::string& file) {
  World w;
  w.file = file;
  YamlMap top(root, file);
  top.Get("name", &w.name);
  top.Require("objects");
  YAML::Node objects = top.Raw("objects");
  if (!objects.IsSequence()) top.Fail("objects", "expected a list of objects");
  int index = 0;
  for (const auto& node : objects) w.objects.push_back(ReadObject(node, file, index++));
  if (top.Has("floor")) {
    YAML::Node floor = top.Raw("floor");
    if (!floor.IsSequence()) top.Fail("floor", "expected a list of floor regions");
    index = 0;
    for (const auto& node : floor) w.floor.push_back(ReadFloorRegion(node, file, index++));
  }
  if (top.Has("walkers")) {
    YAML::Node walkers = top.Raw("walkers");
    if (!walkers.IsSequence()) top.Fail("walkers", "expected a list of walkers");
    index = 0;
    for (const auto& node : walkers) w.walkers.push_back(ReadWalker(node, file, index++));
  }
  {
    YamlMap robot = top.Child("robot");
    std::vector<double> start;
    robot.GetVector("start", 3, &start);
    if (!start.empty()) w.start = Pose2(start[0], start[1], start[2]);
    if (robot.Has("goal")) w.goal = Point(robot, "goal");
    bool look_around = false;
    robot.Get("look_around", &look_around);
    w.look_around_rad = look_around ? 2.0 * M_PI : 0.0;
    if (robot.Has("path")) w.path = Points(robot, "path", "robot.", file, 0);
    robot.Finish();
  }
  top.Finish();
  return w;
}

}  // namespace

World LoadWorld(const std::string& path) { return ReadWorld(io::LoadYamlFile(path), path); }

World ParseWorld(const std::string& yaml_text, const std::string& file_name) {
  return ReadWorld(io::ParseYaml(yaml_text, file_name), file_name);
}

}  // namespace omninav::sim
