#include "omninav/viz/map_picture.h"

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
