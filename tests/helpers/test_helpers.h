#pragma once

#include <string>

#include "omninav/core/sensor_config.h"
#include "omninav/sim/world.h"

namespace omninav::testing {

// A fresh directory under the system's temp dir, removed with everything in it on
// destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void WriteText(const std::string& path, const std::string& text);
std::string ReadText(const std::string& path);
// Path of a file shipped in the repository, e.g. "data/worlds/lab.yaml".
std::string SourcePath(const std::string& relative);

// A box world object (textured unless said otherwise).
sim::WorldObject Box(double cx, double cy, double sx, double sy, double z_min, double z_max,
                     bool textured = true, double yaw = 0.0);
sim::WorldObject Cylinder(double cx, double cy, double r, double z_min, double z_max,
                          bool textured = true);

// Runs a shell command; returns its exit status and captures stdout+stderr in *output.
int RunCommand(const std::string& command, std::string* output);

}  // namespace omninav::testing
