#include "helpers/test_helpers.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace omninav::testing {

TempDir::TempDir() {
  std::string pattern = (fs::temp_directory_path() / "omninav-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string SourcePath(const std::string& relative) {
  return std::string(OMNINAV_SOURCE_DIR) + "/" + relative;
}

sim::WorldObject Box(double cx, double cy, double sx, double sy, double z_min, double z_max,
                     bool textured, double yaw) {
  sim::WorldObject o;
  o.type = sim::WorldObject::Type::kBox;
  o.center = {cx, cy};
  o.size = {sx, sy};
  o.z_min_m = z_min;
  o.z_max_m = z_max;
  o.textured = textured;
  o.yaw_rad = yaw;
  return o;
}

sim::WorldObject Cylinder(double cx, double cy, double r, double z_min, double z_max,
                          bool textured) {
  sim::WorldObject o;
  o.type = sim::WorldObject::Type::kCylinder;
  o.center = {cx, cy};
  o.radius_m = r;
  o.z_min_m = z_min;
  o.z_max_m = z_max;
  o.textured = textured;
  return o;
}

int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) output->append(buf, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace omninav::testing
