#include "omninav/egomotion/tracker.h"

#include <cmath>

#include <Eigen/LU>

namespace omninav::egomotion {

EgoMotionTracker::EgoMotionTracker(const LrfConfig& lrf, const EstimatorOptions& options,
                                   const Pose2& world_T_robot_start)
    : lrf_(lrf),
      options_(options),
      features_options_(options),
      robot_T_lrf_(lrf.mount.planar()),
      world_T_robot_(world_T_robot_start),
      map_(options.local_map, options.correlative, options.point_to_line,
           options.degenerate_ratio) {
  features_options_.method = Method::kFeatures;
}

Eigen::Matrix3d EgoMotionTracker::MapInformation(const MapMatch& m) const {
  return m.hessian / (options_.scan_sigma_m * options_.scan_sigma_m);
}

std::optional<EgoMotionEstimate> EgoMotionTracker::AddScan(
    const LaserRecord& scan, const std::optional<Pose2>& odom_T_robot) {
  ++scans_;
  ScanFeatures cur = ComputeFeatures(scan, lrf_, options_);
  std::optional<EgoMotionEstimate> e;
  const Pose2 world_T_lrf_prev = world_T_robot_ * robot_T_lrf_;
  Pose2 world_T_lrf = world_T_lrf_prev;
  if (prev_) {
    std::optional<Pose2> odom_motion;
    if (odom_T_robot && prev_odom_) {
      odom_motion = robot_T_lrf_.inverse() * Between(*prev_odom_, *odom_T_robot) * robot_T_lrf_;
    }
    e = MatchFirst(cur, world_T_lrf_prev, odom_motion);
    if (e) {
      world_T_lrf = world_T_lrf_prev * e->prev_T_cur;
    } else {
      e = EstimateMotion(*prev_, cur, options_, odom_motion);
      world_T_lrf = MatchLocalMap(cur, world_T_lrf_prev, &e);
    }
    const Pose2 motion = Between(world_T_lrf_prev, world_T_lrf);
    Propagate(world_T_lrf_prev, world_T_lrf, odom_motion.value_or(motion), e ? &*e : nullptr);
    last_motion_ = motion;
  }
  if (options_.local_map.enabled) map_.Insert(cur, world_T_lrf);
  world_T_robot_ = world_T_lrf * robot_T_lrf_.inverse();
  prev_ = std::move(cur);
  prev_odom_ = odom_T_robot;
  return e;
}

void EgoMotionTracker::Propagate(const Pose2& world_T_lrf_prev, const Pose2& world_T_lrf,
                                 const Pose2& motion, const EgoMotionEstimate* e) {
  // The step's covariance (in the previous LRF frame). The scan is counted once: by the
  // local map's match when it matched (below), else by the scan-to-scan refinement, which
  // narrows the step: (I + Q H)^-1 Q, defined for a singular Q (a robot standing) and H.
  const bool map_update = e && e->map_matched && !e->map_information.isZero();
  Eigen::Matrix3d step = OdometryDrift(motion, options_.odometry_noise);
  if (!map_update && e && !e->information.isZero()) {
    step = (Eigen::Matrix3d::Identity() + step * e->information).inverse() * step;
  }
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();  // the step into the world frame
  G.topLeftCorner<2, 2>() = world_T_lrf_prev.rotation();
  // The new pose's dependence on the old one's heading.
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -(world_T_lrf.y - world_T_lrf_prev.y);
  F(1, 2) = world_T_lrf.x - world_T_lrf_prev.x;
  covariance_ = F * covariance_ * F.transpose() + G * step * G.transpose();
  if (map_update) {
    // The Kalman update by the match: (I + P H)^-1 P, defined for a singular H.
    covariance_ =
        (Eigen::Matrix3d::Identity() + covariance_ * e->map_information).inverse() * covariance_;
  }
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
}

Eigen::Matrix3d EgoMotionTracker::covariance() const {
  // world_T_robot = world_T_lrf * lrf_T_robot: the robot's position moves with the heading.
  const Pose2 world_T_lrf = world_T_robot_ * robot_T_lrf_;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -(world_T_robot_.y - world_T_lrf.y);
  F(1, 2) = world_T_robot_.x - world_T_lrf.x;
  return F * covariance_ * F.transpose();
}

std::optional<EgoMotionEstimate> EgoMotionTracker::MatchFirst(
    const ScanFeatures& cur, const Pose2& world_T_lrf_prev,
    const std::optional<Pose2>& odom_motion) {
  const LocalMapOptions& o = options_.local_map;
  if (!o.enabled || o.match_first_score > 1.0 || map_.empty()) return std::nullopt;
  const bool fused = options_.odometry == OdometryUse::kFuse && odom_motion;
  bool matched = false;
  if (auto e = MatchFrom(cur, world_T_lrf_prev, fused ? *odom_motion : last_motion_,
                         fused ? "odometry" : "the last motion", &matched)) {
    return e;
  }
  if (matched || fused || !o.match_first_from_features) return std::nullopt;
  // Without odometry, a turn the last motion did not predict puts the scan outside the map's
  // search window (fhw: scans 0.83 m apart, turns of tens of degrees between them): the
  // features' estimate (Sec. IV; a tenth of the hybrid's time) predicts once more.
  const auto f = EstimateMotion(*prev_, cur, features_options_, std::nullopt);
  if (!f) return std::nullopt;
  return MatchFrom(cur, world_T_lrf_prev, f->prev_T_cur, "the features", &matched);
}

std::optional<EgoMotionEstimate> EgoMotionTracker::MatchFrom(const ScanFeatures& cur,
                                                             const Pose2& world_T_lrf_prev,
                                                             const Pose2& motion,
                                                             const char* predictor,
                                                             bool* accepted) {
  const LocalMapOptions& o = options_.local_map;
  const MapMatch m = map_.Match(cur, world_T_lrf_prev * motion);
  *accepted = m.accepted;
  if (!m.accepted || m.degenerate || m.score < o.match_first_score ||
      m.conditioning < o.match_first_min_conditioning) {
    return std::nullopt;
  }
  EgoMotionEstimate e;
  e.prev_T_cur = Between(world_T_lrf_prev, m.world_T_lrf);
  e.scan_to_scan = motion;
  e.source = std::string("local map from ") + predictor + (m.searched ? " (searched)" : "");
  e.map_matched = true;
  const Pose2 correction = Between(motion, e.prev_T_cur);
  e.map_correction_m = correction.translation().norm();
  e.map_correction_rad = std::fabs(correction.theta);
  e.map_score = m.score;
  e.map_information = MapInformation(m);
  e.score = prev_->grid ? prev_->grid->Score(cur.sparse, e.prev_T_cur) : 0.0;
  return e;
}

Pose2 EgoMotionTracker::MatchLocalMap(const ScanFeatures& cur, const Pose2& world_T_lrf_prev,
                                      std::optional<EgoMotionEstimate>* e) {
  const Pose2 predicted = world_T_lrf_prev * (*e ? (*e)->prev_T_cur : Pose2());
  if (!options_.local_map.enabled || map_.empty()) return predicted;
  const MapMatch m = map_.Match(cur, predicted);
  if (!*e && !m.accepted) return predicted;  // nothing to go on: the pose stays
  if (!*e) {
    EgoMotionEstimate lost;
    lost.source = "local map";
    *e = lost;
  }
  EgoMotionEstimate& est = **e;
  est.scan_to_scan = est.prev_T_cur;
  est.map_score = m.accepted ? m.score : m.predicted_score;
  if (!m.accepted) return predicted;
  const Pose2 correction = Between(predicted, m.world_T_lrf);
  est.map_matched = true;
  est.map_correction_m = correction.translation().norm();
  est.map_correction_rad = std::fabs(correction.theta);
  est.prev_T_cur = Between(world_T_lrf_prev, m.world_T_lrf);
  est.map_information = MapInformation(m);
  est.source += m.searched ? " + local map (searched)" : " + local map";
  return m.world_T_lrf;
}

}  // namespace omninav::egomotion
