#include "omninav/viz/map_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/record_source.h"

namespace fs = std::filesystem;

namespace omninav::viz {

void WriteMapPicture(const std::string& png_path, const io::GrayMap& map,
                     const std::vector<DrawnTrajectory>& trajectories, int scale) {
  cv::Mat gray(map.height, map.width, CV_8UC1, const_cast<uint8_t*>(map.data.data()));
  cv::Mat big;
  cv::resize(gray, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  cv::Mat img;
  cv::cvtColor(big, img, cv::COLOR_GRAY2BGR);
  auto to_px = [&](const Pose2& p) {
    const double u = (p.x - map.origin_x_m) / map.resolution_m * scale;
    const double v = (map.height - (p.y - map.origin_y_m) / map.resolution_m) * scale;
    return cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  };
  int legend_y = 18;
  for (const DrawnTrajectory& d : trajectories) {
    const cv::Scalar color(d.rgb[2], d.rgb[1], d.rgb[0]);
    std::vector<cv::Point> pts;
    for (const StampedPose& sp : d.trajectory->poses()) pts.push_back(to_px(sp.pose));
    if (pts.size() >= 2) cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
    cv::putText(img, d.label, cv::Point(8, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.5, color, 1,
                cv::LINE_AA);
    legend_y += 18;
  }
  std::vector<uint8_t> bytes;
  cv::imencode(".png", img, bytes);
  io::WriteFileAtomic(png_path, std::string(bytes.begin(), bytes.end()));
}

void WriteTrajectoryFigure(const std::string& png_path, const Trajectory& reference,
                           const std::string& reference_label, const Trajectory& odometry,
                           const std::vector<Estimate>& estimates) {
  std::vector<DrawnTrajectory> drawn;
  if (!reference.empty()) drawn.push_back({&reference, {0, 150, 0}, reference_label});
  if (!odometry.empty()) drawn.push_back({&odometry, {220, 40, 40}, "odometry"});
  for (size_t i = 0; i < estimates.size(); ++i) {
    const bool last = i + 1 == estimates.size();
    drawn.push_back(
        {estimates[i].trajectory,
         last ? std::array<uint8_t, 3>{30, 60, 220} : std::array<uint8_t, 3>{230, 150, 0},
         estimates[i].label});
  }
  WriteTrajectoryPlot(png_path, drawn);
}

void WriteTrajectoryPlot(const std::string& png_path,
                         const std::vector<DrawnTrajectory>& trajectories, int width_px) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const DrawnTrajectory& d : trajectories) {
    for (const StampedPose& sp : d.trajectory->poses()) {
      x0 = std::min(x0, sp.pose.x);
      x1 = std::max(x1, sp.pose.x);
      y0 = std::min(y0, sp.pose.y);
      y1 = std::max(y1, sp.pose.y);
    }
  }
  if (x0 > x1) x0 = x1 = y0 = y1 = 0.0;
  const double span = std::max({x1 - x0, y1 - y0, 1.0});
  const double margin = 0.05 * span;
  x0 -= margin;
  x1 += margin;
  y0 -= margin;
  y1 += margin;
  const int left = 60, bottom = 40, top = 20, right = 20;
  const double scale = (width_px - left - right) / (x1 - x0);  // pixels per metre
  const int height_px = static_cast<int>(std::ceil((y1 - y0) * scale)) + top + bottom;
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  auto to_px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(left + (x - x0) * scale)),
                     static_cast<int>(std::lround(top + (y1 - y) * scale)));
  };
  // Grid lines 1, 2 or 5 x 10^k metres apart, about ten across.
  double step = std::pow(10.0, std::floor(std::log10(span / 10.0)));
  if (span / step > 50) {
    step *= 5;
  } else if (span / step > 20) {
    step *= 2;
  }
  const cv::Scalar grid(225, 225, 225), ink(60, 60, 60);
  char label[32];
  for (double x = std::ceil(x0 / step) * step; x <= x1; x += step) {
    cv::line(img, to_px(x, y0), to_px(x, y1), grid, 1);
    std::snprintf(label, sizeof(label), "%g", x);
    cv::putText(img, label, to_px(x, y0) + cv::Point(-10, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink,
                1, cv::LINE_AA);
  }
  for (double y = std::ceil(y0 / step) * step; y <= y1; y += step) {
    cv::line(img, to_px(x0, y), to_px(x1, y), grid, 1);
    std::snprintf(label, sizeof(label), "%g", y);
    cv::putText(img, label, to_px(x0, y) + cv::Point(-50, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, to_px(x0, y0), to_px(x1, y1), ink, 1);
  cv::putText(img, "x [m]", cv::Point(width_px / 2, height_px - 8), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              ink, 1, cv::LINE_AA);
  cv::putText(img, "y [m]", cv::Point(4, top + 12), cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1,
              cv::LINE_AA);
  int legend_y = top + 20;
  for (const DrawnTrajectory& d : trajectories) {
    const cv::Scalar color(d.rgb[2], d.rgb[1], d.rgb[0]);
    std::vector<cv::Point> pts;
    for (const StampedPose& sp : d.trajectory->poses()) pts.push_back(to_px(sp.pose.x, sp.pose.y));
    if (pts.size() >= 2) cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
    cv::line(img, cv::Point(left + 10, legend_y - 4), cv::Point(left + 40, legend_y - 4), color, 2);
    cv::putText(img, d.label, cv::Point(left + 48, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    legend_y += 20;
  }
  std::vector<uint8_t> bytes;
  cv::imencode(".png", img, bytes);
  io::WriteFileAtomic(png_path, std::string(bytes.begin(), bytes.end()));
}

void WriteLogPreview(const std::string& log_dir, const std::string& png_path) {
  const io::GrayMap map =
      io::ReadMapServer((fs::path(log_dir) / "truth" / "occupancy.yaml").string());
  io::ReadOptions options;
  options.load_images = false;
  auto source = io::OpenLog(log_dir, options);
  Trajectory truth, odom;
  while (auto r = source->Next()) {
    if (const auto* t = std::get_if<TruthRecord>(&*r)) truth.Add(t->time_s, t->world_T_robot);
    if (const auto* o = std::get_if<OdomRecord>(&*r)) odom.Add(o->time_s, o->odom_T_robot);
  }
  WriteMapPicture(png_path, map,
                  {{&truth, {0, 160, 0}, "truth"}, {&odom, {220, 40, 40}, "odometry"}});
}

}  // namespace omninav::viz
