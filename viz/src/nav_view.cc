#include "omninav/viz/nav_view.h"

#include <cstdio>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "panel_render.h"

namespace omninav::viz {

struct NavView::Impl {
  bool window = false;
  std::string video_path;
  double fps = 10.0;
  cv::VideoWriter writer;
  cv::Mat last;
};

NavView::NavView(bool window, const std::string& video_path, double fps)
    : impl_(std::make_unique<Impl>()) {
  impl_->window = window;
  impl_->video_path = video_path;
  impl_->fps = fps;
  if (window) cv::namedWindow("omninav", cv::WINDOW_AUTOSIZE);
}

NavView::~NavView() {
  if (impl_->writer.isOpened()) impl_->writer.release();
  if (impl_->window) cv::destroyWindow("omninav");
}

void NavView::Frame(const mapping::MapBuilder& map, const mapping::CellBox& block,
                    const Pose2& world_T_robot, const std::vector<Eigen::Vector2d>& path,
                    const Eigen::Vector2d& goal, double v_mps, double omega_radps, double time_s) {
  cv::Mat img = RenderPanel(map, block, world_T_robot, nullptr, 2, &path, &goal);
  char text[128];
  std::snprintf(text, sizeof(text), "t %.1f s   v %.2f m/s   omega %+.2f rad/s", time_s, v_mps,
                omega_radps);
  cv::copyMakeBorder(img, img, 0, 24, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
  cv::putText(img, text, cv::Point(6, img.rows - 7), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 160), 1, cv::LINE_AA);
  if (!impl_->video_path.empty()) {
    if (!impl_->writer.isOpened()) {
      impl_->writer.open(impl_->video_path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), impl_->fps,
                         img.size());
      if (!impl_->writer.isOpened()) throw IoError(impl_->video_path, "cannot open for video");
    }
    impl_->writer.write(img);
  }
  if (impl_->window) {
    cv::imshow("omninav", img);
    cv::waitKey(1);
  }
  impl_->last = img;
  ++frames_;
}

void NavView::SaveLast(const std::string& png_path) const {
  std::vector<uint8_t> png;
  if (impl_->last.empty() || !cv::imencode(".png", impl_->last, png)) {
    throw IoError(png_path, "no frame to save");
  }
  io::WriteFileAtomic(png_path, std::string(png.begin(), png.end()));
}

}  // namespace omninav::viz
