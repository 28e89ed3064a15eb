#pragma once

// PCL types: include this only where the points are used (mapping, exports), not from
// widely included headers.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

#include "omninav/core/pose2.h"
#include "omninav/core/records.h"
#include "omninav/stereo/omni_stereo_model.h"

namespace omninav::stereo {

// A reprojected disparity image: one point per matched pixel, with the column and the
// disparity it came from.
struct StereoPoints {
  pcl::PointCloud<pcl::PointXYZ> cloud;  // robot frame (m)
  std::vector<uint16_t> row;
  std::vector<uint16_t> column;
  std::vector<float> disparity_px;
};

// Where a matched pixel lies relative to the floor, decided in disparity space where the
// matching noise is known: a pixel looking down at row slope s < 0 would see the floor at
// rho_f = H / -s, i.e. disparity d_f = focal * baseline / rho_f. Within k sigma of d_f it is
// floor, clearly nearer it is something standing on the floor, clearly farther it is a
// mismatch (nothing is seen through the floor). Pixels looking up are never floor.
enum class PixelKind : uint8_t { kFloor, kAboveFloor, kBelowFloor };
inline PixelKind ClassifyPixel(const OmniStereoModel& model, int row, double disparity_px,
                               double k) {
  const double slope = model.RowSlope(row);
  if (slope >= 0.0) return PixelKind::kAboveFloor;
  const double d_floor = model.FloorDisparity(row);
  const double tolerance = k * model.config().disparity_sigma_px;
  if (disparity_px > d_floor + tolerance) return PixelKind::kAboveFloor;
  if (disparity_px < d_floor - tolerance) return PixelKind::kBelowFloor;
  return PixelKind::kFloor;
}

// Reprojects every matched pixel (log v1 model) into the robot frame; `out` is reused.
void ReprojectDisparity(const DisparityImage& image, const OmniStereoModel& model,
                        StereoPoints* out);

// Transforms a robot-frame cloud into the world frame (z unchanged).
void RobotToWorld(const pcl::PointCloud<pcl::PointXYZ>& robot, const Pose2& world_T_robot,
                  pcl::PointCloud<pcl::PointXYZ>* world);

}  // namespace omninav::stereo
