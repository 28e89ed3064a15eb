#include "omninav/viz/map_panel.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "omninav/io/atomic_output.h"
#include "panel_render.h"

namespace omninav::viz {
namespace {

constexpr int kGap = 6;

cv::Point ToPixel(const Eigen::Vector2d& p, const mapping::CellBox& block, double res, int scale,
                  int x_offset) {
  const double u = (p.x() / res - block.min.x) * scale + x_offset;
  const double v = (block.max.y + 1 - p.y() / res) * scale;
  return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
}

void DrawRobot(cv::Mat& img, const Pose2& pose, const mapping::CellBox& block, double res,
               int scale, int x_offset) {
  const double size = 0.35;  // m
  const Eigen::Vector2d tip = pose * Eigen::Vector2d(size, 0.0);
  const Eigen::Vector2d left = pose * Eigen::Vector2d(-0.5 * size, 0.5 * size);
  const Eigen::Vector2d right = pose * Eigen::Vector2d(-0.5 * size, -0.5 * size);
  std::vector<cv::Point> tri = {ToPixel(tip, block, res, scale, x_offset),
                                ToPixel(left, block, res, scale, x_offset),
                                ToPixel(right, block, res, scale, x_offset)};
  cv::fillConvexPoly(img, tri, cv::Scalar(0, 0, 255), cv::LINE_AA);
}

}  // namespace

cv::Mat RenderPanel(const mapping::MapBuilder& map, const mapping::CellBox& block,
                    const Pose2& world_T_robot, const Trajectory* trajectory, int scale,
                    const std::vector<Eigen::Vector2d>* path, const Eigen::Vector2d* goal) {
  const double res = map.options().grid.resolution_m;
  const int w = block.width();
  const int h = block.height();
  cv::Mat panels[3];
  for (auto& p : panels) p = cv::Mat(h, w, CV_8UC1, cv::Scalar(128));
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      const mapping::CellIndex c{block.min.x + ix, block.min.y + iy};
      const mapping::MapCell& mc = map.cell(c);
      const int row = h - 1 - iy;
      if (map.stereo_present() && mc.stereo.touched) {
        panels[0].at<uint8_t>(row, ix) =
            static_cast<uint8_t>(std::lround(255.0 * map.StereoProbability(c)));
      }
      if (mc.lrf.touched) {
        panels[1].at<uint8_t>(row, ix) =
            static_cast<uint8_t>(std::lround(255.0 * map.LrfProbability(c)));
      }
      if (map.Observed(c)) panels[2].at<uint8_t>(row, ix) = map.Free(c) ? 255 : 0;
    }
  }
  const int pw = w * scale;
  cv::Mat img(h * scale + 24, 3 * pw + 2 * kGap, CV_8UC3, cv::Scalar(255, 255, 255));
  const char* titles[3] = {"stereo P(occupied)", "LRF P(occupied)", "free space"};
  for (int k = 0; k < 3; ++k) {
    cv::Mat big, color;
    cv::resize(panels[k], big, cv::Size(), scale, scale, cv::INTER_NEAREST);
    cv::cvtColor(big, color, cv::COLOR_GRAY2BGR);
    const int x0 = k * (pw + kGap);
    color.copyTo(img(cv::Rect(x0, 24, pw, h * scale)));
    cv::putText(img, titles[k], cv::Point(x0 + 4, 17), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::Mat body = img(cv::Rect(0, 24, img.cols, h * scale));
  if (trajectory != nullptr && trajectory->size() >= 2) {
    std::vector<cv::Point> pts;
    const int x0 = 2 * (pw + kGap);
    for (const StampedPose& sp : trajectory->poses()) {
      pts.push_back(ToPixel(sp.pose.translation(), block, res, scale, x0));
    }
    cv::polylines(body, pts, false, cv::Scalar(220, 120, 0), 1, cv::LINE_AA);
  }
  for (int k = 0; k < 3; ++k) {
    const int x0 = k * (pw + kGap);
    if (path != nullptr && path->size() >= 2) {
      std::vector<cv::Point> pts;
      for (const auto& p : *path) pts.push_back(ToPixel(p, block, res, scale, x0));
      cv::polylines(body, pts, false, cv::Scalar(0, 200, 0), 2, cv::LINE_AA);
    }
    if (goal != nullptr) {
      cv::drawMarker(body, ToPixel(*goal, block, res, scale, x0), cv::Scalar(0, 140, 255),
                     cv::MARKER_STAR, 14, 2, cv::LINE_AA);
    }
    DrawRobot(body, world_T_robot, block, res, scale, x0);
  }
  return img;
}

void WritePanel(const std::string& png_path, const mapping::MapBuilder& map,
                const mapping::CellBox& block, const Pose2& world_T_robot,
                const Trajectory* trajectory, int scale) {
  const cv::Mat img = RenderPanel(map, block, world_T_robot, trajectory, scale, nullptr, nullptr);
  std::vector<uint8_t> png;
  cv::imencode(".png", img, png);
  io::WriteFileAtomic(png_path, std::string(png.begin(), png.end()));
}

}  // namespace omninav::viz
