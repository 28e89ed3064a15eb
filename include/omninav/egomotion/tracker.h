#pragma once

#include <optional>

#include "omninav/core/pose2.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/estimator.h"

namespace omninav::egomotion {

// Dead reckoning from the LRF: the robot's pose in the world, accumulated scan to scan by
// EstimateMotion - the pose source of the mapping (Sec. IV: "so that observations can be
// integrated into the map").
class EgoMotionTracker {
 public:
  EgoMotionTracker(const LrfConfig& lrf, const EstimatorOptions& options,
                   const Pose2& world_T_robot_start = Pose2());

  // One scan, with the odometry pose at its time when known (used with OdometryUse::kFuse).
  // Returns the estimate between the previous scan and this one (std::nullopt for the first
  // scan, or when nothing could be estimated: the pose then stays where it was).
  std::optional<EgoMotionEstimate> AddScan(const LaserRecord& scan,
                                           const std::optional<Pose2>& odom_T_robot = {});

  const Pose2& world_T_robot() const { return world_T_robot_; }
  long scans() const { return scans_; }

 private:
  LrfConfig lrf_;
  EstimatorOptions options_;
  Pose2 robot_T_lrf_;
  Pose2 world_T_robot_;
  std::optional<ScanFeatures> prev_;
  std::optional<Pose2> prev_odom_;
  long scans_ = 0;
};

}  // namespace omninav::egomotion
