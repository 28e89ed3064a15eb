#include "omninav/egomotion/tracker.h"

namespace omninav::egomotion {

EgoMotionTracker::EgoMotionTracker(const LrfConfig& lrf, const EstimatorOptions& options,
                                   const Pose2& world_T_robot_start)
    : lrf_(lrf),
      options_(options),
      robot_T_lrf_(lrf.mount.planar()),
      world_T_robot_(world_T_robot_start) {}

std::optional<EgoMotionEstimate> EgoMotionTracker::AddScan(
    const LaserRecord& scan, const std::optional<Pose2>& odom_T_robot) {
  ++scans_;
  ScanFeatures cur = ComputeFeatures(scan, lrf_, options_);
  std::optional<EgoMotionEstimate> e;
  if (prev_) {
    std::optional<Pose2> odom_motion;
    if (odom_T_robot && prev_odom_) {
      odom_motion = robot_T_lrf_.inverse() * Between(*prev_odom_, *odom_T_robot) * robot_T_lrf_;
    }
    e = EstimateMotion(*prev_, cur, options_, odom_motion);
    if (e)
      world_T_robot_ = world_T_robot_ * (robot_T_lrf_ * e->prev_T_cur * robot_T_lrf_.inverse());
  }
  prev_ = std::move(cur);
  prev_odom_ = odom_T_robot;
  return e;
}

}  // namespace omninav::egomotion
