#include "omninav/stereo/disparity_cloud.h"

#include <pcl/common/transforms.h>

#include <cmath>

namespace omninav::stereo {

void ReprojectDisparity(const DisparityImage& image, const OmniStereoModel& model,
                        StereoPoints* out) {
  const StereoConfig& c = model.config();
  out->cloud.clear();
  out->row.clear();
  out->column.clear();
  out->disparity_px.clear();
  const float inv_scale = static_cast<float>(1.0 / c.disparity_scale);
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      const uint16_t v = image.at(row, col);
      if (v == 0) continue;
      const float d = v * inv_scale;
      const Eigen::Vector3d p = model.Reproject(row, col, d);
      out->cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                         static_cast<float>(p.z())));
      out->row.push_back(static_cast<uint16_t>(row));
      out->column.push_back(static_cast<uint16_t>(col));
      out->disparity_px.push_back(d);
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
