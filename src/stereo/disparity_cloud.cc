#include "omninav/stereo/disparity_cloud.h"

#include <pcl/common/transforms.h>

#include <algorithm>
#include <cmath>

namespace omninav::stereo {

void ReprojectDisparity(const DisparityImage& image, const OmniStereoModel& model,
                        StereoPoints* out) {
  const StereoConfig& c = model.config();
  // Counted first, then written in place: four push_backs a pixel cost more than the count.
  const size_t n =
      image.data.size() - static_cast<size_t>(std::count(image.data.begin(), image.data.end(), 0));
  out->cloud.resize(n);
  out->row.resize(n);
  out->column.resize(n);
  out->disparity_px.resize(n);
  const float inv_scale = static_cast<float>(1.0 / c.disparity_scale);
  size_t i = 0;
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      const uint16_t v = image.at(row, col);
      if (v == 0) continue;
      const float d = v * inv_scale;
      const Eigen::Vector3d p = model.Reproject(row, col, d);
      out->cloud[i] = pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                    static_cast<float>(p.z()));
      out->row[i] = static_cast<uint16_t>(row);
      out->column[i] = static_cast<uint16_t>(col);
      out->disparity_px[i] = d;
      ++i;
    }
  }
}

void RobotToWorld(const pcl::PointCloud<pcl::PointXYZ>& robot, const Pose2& world_T_robot,
                  pcl::PointCloud<pcl::PointXYZ>* world) {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.translation() << static_cast<float>(world_T_robot.x), static_cast<float>(world_T_robot.y), 0.0f;
  t.rotate(Eigen::AngleAxisf(static_cast<float>(world_T_robot.theta), Eigen::Vector3f::UnitZ()));
  pcl::transformPointCloud(robot, *world, t);
}

}  // namespace omninav::stereo
