#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "omninav/core/trajectory.h"
#include "omninav/io/map_server.h"

namespace omninav::viz {

struct DrawnTrajectory {
  const Trajectory* trajectory = nullptr;
  std::array<uint8_t, 3> rgb{255, 0, 0};
  std::string label;
};

// Draws trajectories over a map_server map (scaled up by `scale` pixels per cell) with a
// legend, and writes it as a PNG atomically. Throws IoError.
void WriteMapPicture(const std::string& png_path, const io::GrayMap& map,
                     const std::vector<DrawnTrajectory>& trajectories, int scale = 2);

// A plot of trajectories in the plane, as the paper's Fig. 9: white background, a metric grid
// with labelled lines, equal scales, a legend; `width_px` wide, the height following the
// trajectories' extent. Written as a PNG atomically. Throws IoError.
void WriteTrajectoryPlot(const std::string& png_path,
                         const std::vector<DrawnTrajectory>& trajectories, int width_px = 900);

// The trajectories figure of `build` and `egomotion` (Fig. 9) in one style: the reference
// (green, when not empty), odometry (red, when not empty), then the estimates, the last in
// blue (the one the output is about), any before it in orange.
struct Estimate {
  const Trajectory* trajectory = nullptr;
  std::string label;
};
void WriteTrajectoryFigure(const std::string& png_path, const Trajectory& reference,
                           const std::string& reference_label, const Trajectory& odometry,
                           const std::vector<Estimate>& estimates);

// For a simulated log: its truth map with the true and the odometry trajectories, written
// to `png_path`. Throws like io::OpenLog.
void WriteLogPreview(const std::string& log_dir, const std::string& png_path);

}  // namespace omninav::viz
