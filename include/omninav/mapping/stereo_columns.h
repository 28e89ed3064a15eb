#pragma once

#include <cstdint>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/stereo/omni_stereo_model.h"

namespace omninav::stereo {
struct StereoPoints;
enum class PixelKind : uint8_t;
}  // namespace omninav::stereo

namespace omninav::mapping {

// What one column (bearing) of a disparity image says, for the map update (Sec. II-B.1
// and III). Ranges are horizontal distances from the stereo axis.
struct StereoColumn {
  bool any_match = false;     // false: a direction with no range measurement
  bool has_obstacle = false;  // a point clearly above the floor, below the robot's height
  double range_m = 0.0;       // R: the nearest supported obstacle (may lie beyond the
                              // mapping range: then it only clears the space before it)
  double range_min_m = 0.0;   // R_min, R_max: its interval from d -/+ k * disparity_sigma
  double range_max_m = 0.0;
  double height_m = 0.0;     // h: the lowest obstacle point within [R_min, R_max]
  bool has_floor = false;    // floor pixels were matched (stereo::ClassifyPixel)
  double floor_far_m = 0.0;  // the near edge of the farthest floor pixel's footprint
};

struct ColumnOptions {
  double floor_margin_m = 0.05;
  double robot_height_m = 1.10;
  double range_k = 2.0;
  double floor_k = 3.0;         // stereo::ClassifyPixel tolerance
  double max_range_m = 8.0;     // floor points farther than this are not used
  int min_support = 2;          // obstacle points needed within an interval to accept it
  int interval_pixels_max = 1;  // the interval shrinks as 1/sqrt(min(pixels, this))
};

// Summarises a reprojected frame column by column; `columns` gets model.width() entries.
// `kinds`, when given, gets each point's stereo::PixelKind, so that callers do
// not classify the pixels again; `nearest_first`, per column, the indices of the points it
// took for obstacle points (above the floor, below the robot's height, at any range), by
// disparity, largest first, then by index.
void ExtractColumns(const stereo::StereoPoints& points, const stereo::OmniStereoModel& model,
                    const ColumnOptions& options, std::vector<StereoColumn>* columns,
                    std::vector<stereo::PixelKind>* kinds = nullptr,
                    std::vector<std::vector<int>>* nearest_first = nullptr);

}  // namespace omninav::mapping
