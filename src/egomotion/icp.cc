#include "omninav/egomotion/icp.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include <cmath>

namespace omninav::egomotion {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr ToCloud(const Points2& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

}  // namespace

IcpResult IcpAlign(const Points2& prev, const Points2& cur, const Pose2& initial,
                   const IcpOptions& options) {
  IcpResult result;
  result.prev_T_cur = initial;
  if (prev.size() < 3 || cur.size() < 3) return result;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setTransformationEstimation(
      pcl::make_shared<
          pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>>());
  icp.setInputSource(ToCloud(cur));
  icp.setInputTarget(ToCloud(prev));
  icp.setMaxCorrespondenceDistance(options.max_correspondence_m);
  icp.setMaximumIterations(options.max_iterations);
  icp.setTransformationEpsilon(options.transformation_epsilon);
  Eigen::Matrix4f guess = Eigen::Matrix4f::Identity();
  const float c = static_cast<float>(std::cos(initial.theta));
  const float s = static_cast<float>(std::sin(initial.theta));
  guess(0, 0) = c;
  guess(0, 1) = -s;
  guess(1, 0) = s;
  guess(1, 1) = c;
  guess(0, 3) = static_cast<float>(initial.x);
  guess(1, 3) = static_cast<float>(initial.y);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned, guess);
  result.converged = icp.hasConverged();
  result.fitness = icp.getFitnessScore(options.max_correspondence_m);
  const Eigen::Matrix4f t = icp.getFinalTransformation();
  result.prev_T_cur = Pose2(t(0, 3), t(1, 3), std::atan2(t(1, 0), t(0, 0)));
  return result;
}

}  // namespace omninav::egomotion
