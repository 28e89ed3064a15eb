#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace omninav::io {

// An 8-bit map in the ROS map_server convention: row 0 is the top of the image (the
// highest y), `origin` is the world position of the lower-left corner of the bottom-left
// pixel. Values: 0 occupied, 254 free, 205 never observed (for probability layers:
// 254 * (1 - P)).
struct GrayMap {
  int width = 0;
  int height = 0;
  double resolution_m = 0.05;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  std::vector<uint8_t> data;  // row-major, width * height

  static constexpr uint8_t kOccupied = 0;
  static constexpr uint8_t kFree = 254;
  static constexpr uint8_t kUnknown = 205;

  GrayMap() = default;
  GrayMap(int w, int h, double resolution, double ox, double oy, uint8_t fill)
      : width(w),
        height(h),
        resolution_m(resolution),
        origin_x_m(ox),
        origin_y_m(oy),
        data(static_cast<size_t>(w) * h, fill) {}
  // Access by cell index (ix from the left, iy from the bottom).
  uint8_t& cell(int ix, int iy) { return data[static_cast<size_t>(height - 1 - iy) * width + ix]; }
  uint8_t cell(int ix, int iy) const {
    return data[static_cast<size_t>(height - 1 - iy) * width + ix];
  }
};

// Writes `<base>.pgm` (binary P5) and `<base>.yaml` atomically. Throws IoError.
void WriteMapServer(const std::string& base, const GrayMap& map, double occupied_thresh = 0.65,
                    double free_thresh = 0.196);
// Reads a map_server YAML and the PGM it names. Throws IoError / InputError.
GrayMap ReadMapServer(const std::string& yaml_path);

}  // namespace omninav::io
