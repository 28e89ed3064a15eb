#pragma once

#include <optional>

#include <Eigen/Core>

#include "omninav/core/pose2.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"
#include "omninav/egomotion/estimator.h"

namespace omninav::egomotion {

// The robot's pose in the world from the LRF - the pose source of the mapping (Sec. IV: "so
// that observations can be integrated into the map"): each scan's motion from the one
// before by EstimateMotion (the paper's features, the correlative search, PCL ICP, odometry
// fused), then that prediction refined against a local map of key scans
// (EstimatorOptions::local_map), so that heading errors do not add up while the robot stays
// in an area it has seen.
class EgoMotionTracker {
 public:
  EgoMotionTracker(const LrfConfig& lrf, const EstimatorOptions& options,
                   const Pose2& world_T_robot_start = Pose2());

  // One scan, with the odometry pose at its time when known (used with OdometryUse::kFuse).
  // Returns the estimate between the previous scan and this one (std::nullopt for the first
  // scan, or when nothing could be estimated: the pose then stays where it was);
  // prev_T_cur is the final motion, after the local map.
  std::optional<EgoMotionEstimate> AddScan(const LaserRecord& scan,
                                           const std::optional<Pose2>& odom_T_robot = {});

  const Pose2& world_T_robot() const { return world_T_robot_; }
  // The covariance over (x, y, theta) of world_T_robot() relative to the local map, in the
  // world frame: each step adds its own (odometry's, or a motion of that size without
  // odometry, narrowed by the scans' information), each accepted local-map match narrows it
  // by the map's (a Kalman update). Bounded while the robot stays in a known area; it grows
  // where the scans leave a direction free (along a corridor). Zero at the start.
  Eigen::Matrix3d covariance() const;
  long scans() const { return scans_; }
  const LocalScanMap& local_map() const { return map_; }
  // The last scan's points and features (computed once, for the pose graph too).
  const ScanFeatures* last_scan() const { return prev_ ? &*prev_ : nullptr; }

 private:
  // The scan matched against the local map from the predicted motion, when that match is
  // confident; std::nullopt otherwise.
  std::optional<EgoMotionEstimate> MatchFirst(const ScanFeatures& cur,
                                              const Pose2& world_T_lrf_prev,
                                              const std::optional<Pose2>& odom_motion);
  // The scan matched against the local map from `motion` (from the previous scan's pose),
  // when that match is confident; `accepted`: the map accepted the match at all.
  std::optional<EgoMotionEstimate> MatchFrom(const ScanFeatures& cur, const Pose2& world_T_lrf_prev,
                                             const Pose2& motion, const char* predictor,
                                             bool* accepted);
  // Refines `e` (from the previous scan's pose) against the local map.
  Pose2 MatchLocalMap(const ScanFeatures& cur, const Pose2& world_T_lrf_prev,
                      std::optional<EgoMotionEstimate>* e);

  Eigen::Matrix3d MapInformation(const MapMatch& m) const;
  // The covariance from the previous LRF pose to the new one, by `e` (or by nothing).
  void Propagate(const Pose2& world_T_lrf_prev, const Pose2& world_T_lrf, const Pose2& motion,
                 const EgoMotionEstimate* e);

  LrfConfig lrf_;
  EstimatorOptions options_;
  EstimatorOptions features_options_;  // options_ with the features' method (MatchFirst)
  Pose2 robot_T_lrf_;
  Pose2 world_T_robot_;
  std::optional<ScanFeatures> prev_;
  LocalScanMap map_;
  std::optional<Pose2> prev_odom_;
  Pose2 last_motion_;  // the LRF's last motion, the constant-velocity prediction
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();  // of world_T_lrf (covariance())
  long scans_ = 0;
};

}  // namespace omninav::egomotion
