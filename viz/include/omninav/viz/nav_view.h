#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/pose2.h"
#include "omninav/mapping/map_builder.h"

namespace omninav::viz {

// The navigation's live view: at each cycle the stereo layer, the LRF layer and the
// free-space map of the robot's window, with the robot, the chosen path and the goal, and
// the speed; shown in a window (OpenCV highgui) and/or written to a video file (MJPG AVI).
class NavView {
 public:
  // `window`: open a window (needs a display); `video_path`: write frames there ("" none).
  NavView(bool window, const std::string& video_path, double fps = 10.0);
  ~NavView();
  NavView(const NavView&) = delete;
  NavView& operator=(const NavView&) = delete;

  void Frame(const mapping::MapBuilder& map, const mapping::CellBox& block,
             const Pose2& world_T_robot, const std::vector<Eigen::Vector2d>& path,
             const Eigen::Vector2d& goal, double v_mps, double omega_radps, double time_s);
  // The last frame as a PNG (for tests and thumbnails). Throws IoError.
  void SaveLast(const std::string& png_path) const;
  long frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long frames_ = 0;
};

}  // namespace omninav::viz
