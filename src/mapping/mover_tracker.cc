// MoverTracker's steps for one scan: predict the tracks to the scan's time, cut the returns
// into clusters, continue each track with the cluster nearest its prediction, start tracks
// from clusters standing in free space, drop what is lost or static, and mark the beams that
// hit a track.

#include <algorithm>
#include <cmath>
#include <tuple>

#include <Eigen/LU>

#include "omninav/mapping/grid_index.h"
#include "omninav/mapping/movers.h"
#include "omninav/mapping/occupancy_map.h"

namespace omninav::mapping {

MoverTracker::MoverTracker(const MoverOptions& options, const LrfConfig& lrf, double resolution_m)
    : options_(options), lrf_(lrf), resolution_m_(resolution_m) {}

void MoverTracker::Update(const LaserRecord& scan, const Pose2& world_T_robot,
                          const OccupancyMap& map) {
  beams_.assign(scan.ranges_m.size(), 0);
  if (!options_.enabled) return;
  Predict(scan.time_s);
  FindClusters(scan, world_T_robot * lrf_.mount.planar(), map);
  const std::vector<int> track_of = Associate();
  auto mark = [&](const Cluster& c) {
    for (int b = c.first; b <= c.last; ++b) beams_[b] = 1;
  };
  for (size_t c = 0; c < clusters_.size(); ++c) {
    if (track_of[c] < 0) continue;
    Mover& m = tracks_[track_of[c]];
    Correct(&m, clusters_[c].center, scan.time_s);
    if (m.confirmed) mark(clusters_[c]);
  }
  // A dynamic cluster that continues no track starts one - unless it lies beside a mover
  // just seen: the same person cut in two (legs, an edge in front): the mover's too.
  for (size_t c = 0; c < clusters_.size(); ++c) {
    if (track_of[c] >= 0 || !clusters_[c].dynamic) continue;
    const bool beside = std::any_of(tracks_.begin(), tracks_.end(), [&](const Mover& m) {
      return m.confirmed && m.seen_s == scan.time_s &&
             (m.position - clusters_[c].center).norm() <= options_.gate_m;
    });
    if (beside) {
      mark(clusters_[c]);
    } else {
      StartTrack(clusters_[c].center, scan.time_s);
    }
  }
  Prune(scan.time_s);
}

void MoverTracker::StartTrack(const Eigen::Vector2d& at, double t) {
  Mover m;
  m.id = next_id_++;
  m.position = m.born_at = m.seen_at = at;
  m.time_s = m.seen_s = m.born_s = t;
  const double p = options_.position_sigma_m * options_.position_sigma_m;
  m.covariance.diagonal() << p, p, 1.0, 1.0;  // walking pace unknown: 1 m/s
  m.hits = 1;
  tracks_.push_back(m);
  ++retired_.tracks;
}

// Clusters of consecutive returns, person-sized, with their centres (the returns' centroid,
// moved away from the LRF by 2/pi of the radius: the centroid of a circle's visible half).
void MoverTracker::FindClusters(const LaserRecord& scan, const Pose2& world_T_lrf,
                                const OccupancyMap& map) {
  const int n = static_cast<int>(std::min(scan.ranges_m.size(), static_cast<size_t>(lrf_.beams)));
  points_.resize(n);
  valid_.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i];
    if (!lrf_.IsReturn(r)) continue;
    const double b = lrf_.BeamBearing(i);
    points_[i] = world_T_lrf * Eigen::Vector2d(r * std::cos(b), r * std::sin(b));
    valid_[i] = 1;
  }
  clusters_.clear();
  const Eigen::Vector2d origin = world_T_lrf.translation();
  for (int first = 0; first < n;) {
    if (!valid_[first]) {
      ++first;
      continue;
    }
    int last = first;
    while (last + 1 < n && valid_[last + 1] &&
           (points_[last + 1] - points_[last]).norm() <= options_.cluster_gap_m) {
      ++last;
    }
    const int count = last - first + 1;
    if (count >= options_.min_points &&
        (points_[last] - points_[first]).norm() <= options_.max_extent_m) {
      Cluster c;
      c.first = first;
      c.last = last;
      int in_free = 0;
      for (int i = first; i <= last; ++i) {
        c.center += points_[i];
        in_free += InFreeCell(points_[i], map);
      }
      c.center /= count;
      const Eigen::Vector2d away = (c.center - origin).normalized();
      c.center += away * (2.0 / M_PI) * options_.person_radius_m;
      c.dynamic = in_free >= options_.dynamic_share * count;
      clusters_.push_back(c);
    }
    first = last + 1;
  }
}

// A return in a cell the LRF layer holds free, with no LRF obstacle next to it (a return on
// a static surface, a cell off by the pose's error, is not).
bool MoverTracker::InFreeCell(const Eigen::Vector2d& p, const OccupancyMap& map) const {
  const CellIndex c = WorldToCell(p, resolution_m_);
  if (map.LrfClass(c) != CellClass::kFree) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (map.LrfClass({c.x + dx, c.y + dy}) == CellClass::kObstacle) return false;
    }
  }
  return true;
}

// The constant-velocity model: x' = x + v dt, with white acceleration noise.
void MoverTracker::Predict(double t) {
  const double q = options_.accel_sigma_mps2 * options_.accel_sigma_mps2;
  for (Mover& m : tracks_) {
    const double dt = std::max(0.0, t - m.time_s);
    Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
    F(0, 2) = F(1, 3) = dt;
    Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
    const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
    for (int a = 0; a < 2; ++a) {
      Q(a, a) = dt4 / 4.0 * q;
      Q(a, a + 2) = Q(a + 2, a) = dt3 / 2.0 * q;
      Q(a + 2, a + 2) = dt2 * q;
    }
    m.position += m.velocity * dt;
    m.covariance = F * m.covariance * F.transpose() + Q;
    m.time_s = t;
  }
}

// Greedy nearest-first: the closest cluster-track pair within the gate is taken first, and
// each cluster and track once.
std::vector<int> MoverTracker::Associate() const {
  std::vector<std::tuple<double, int, int>> pairs;
  for (size_t c = 0; c < clusters_.size(); ++c) {
    for (size_t k = 0; k < tracks_.size(); ++k) {
      const double d = (clusters_[c].center - tracks_[k].position).norm();
      if (d <= options_.gate_m) pairs.emplace_back(d, static_cast<int>(c), static_cast<int>(k));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(clusters_.size(), -1);
  std::vector<uint8_t> taken(tracks_.size(), 0);
  for (const auto& [d, c, k] : pairs) {
    if (track_of[c] >= 0 || taken[k]) continue;
    track_of[c] = k;
    taken[k] = 1;
  }
  return track_of;
}

// The Kalman update with a position measurement.
void MoverTracker::Correct(Mover* m, const Eigen::Vector2d& z, double t) {
  const double r = options_.position_sigma_m * options_.position_sigma_m;
  const Eigen::Matrix2d S = m->covariance.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = m->covariance.leftCols<2>() * S.inverse();
  const Eigen::Vector2d innovation = z - m->position;
  Eigen::Vector4d x;
  x << m->position, m->velocity;
  x += K * innovation;
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  m->covariance = (Eigen::Matrix4d::Identity() - K * H) * m->covariance;
  m->position = x.head<2>();
  m->velocity = x.tail<2>();
  m->length_m += (m->position - m->seen_at).norm();
  m->seen_at = m->position;
  m->seen_s = t;
  ++m->hits;
  if (!m->confirmed && m->hits >= options_.confirm_hits &&
      (m->position - m->born_at).norm() >= options_.confirm_move_m) {
    m->confirmed = true;
  }
  if (m->velocity.norm() >= options_.stationary_mps) {
    m->slow_since_s = -1.0;
  } else if (m->slow_since_s < 0.0) {
    m->slow_since_s = t;
  }
}

void MoverTracker::Prune(double t) {
  auto dropped = [&](const Mover& m) {
    const bool gone = t - m.seen_s > options_.lost_s;
    const bool never_moved = !m.confirmed && t - m.born_s > options_.tentative_s;
    const bool standing =
        m.confirmed && m.slow_since_s >= 0.0 && t - m.slow_since_s > options_.stationary_s;
    return gone || never_moved || standing;
  };
  for (const Mover& m : tracks_) {
    if (dropped(m)) Retire(m);
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), dropped), tracks_.end());
}

void MoverTracker::Retire(const Mover& m) {
  if (!m.confirmed) return;
  ++retired_.movers;
  retired_.total_m += m.length_m;
  retired_.longest_m = std::max(retired_.longest_m, m.length_m);
}

MoverSummary MoverTracker::Summary() const {
  MoverSummary s = retired_;
  for (const Mover& m : tracks_) {
    if (!m.confirmed) continue;
    ++s.movers;
    s.total_m += m.length_m;
    s.longest_m = std::max(s.longest_m, m.length_m);
  }
  return s;
}

LaserRecord MoverTracker::WithoutMovers(const LaserRecord& scan, const Pose2& world_T_robot) const {
  LaserRecord out = scan;
  const std::vector<MoverDisc> discs = DiscsAt(scan.time_s);
  if (discs.empty()) return out;
  const Pose2 world_T_lrf = world_T_robot * lrf_.mount.planar();
  for (size_t i = 0; i < out.ranges_m.size(); ++i) {
    const double r = out.ranges_m[i];
    if (!lrf_.IsReturn(r)) continue;
    const double b = lrf_.BeamBearing(static_cast<int>(i));
    const Eigen::Vector2d p = world_T_lrf * Eigen::Vector2d(r * std::cos(b), r * std::sin(b));
    for (const MoverDisc& d : discs) {
      if (d.Contains(p)) {
        out.ranges_m[i] = 0.0;
        break;
      }
    }
  }
  return out;
}

std::vector<MoverDisc> MoverTracker::DiscsAt(double t) const {
  std::vector<MoverDisc> discs;
  for (const Mover& m : tracks_) {
    if (m.confirmed) discs.push_back({m.At(t), options_.person_radius_m + options_.mask_margin_m});
  }
  return discs;
}

std::vector<MoverDisc> MoverTracker::PredictedFrom(double t) const {
  constexpr double kStepS = 0.25;
  std::vector<MoverDisc> discs;
  for (const Mover& m : tracks_) {
    const double horizon = m.confirmed ? options_.predict_s : 0.0;
    for (double dt = 0.0; dt <= horizon + 1e-9; dt += kStepS) {
      discs.push_back({m.At(t + dt), options_.person_radius_m});
    }
    // One the LRF no longer sees (beside the robot, out of its field) may have stopped
    // where it was last seen.
    if (m.seen_s < t) discs.push_back({m.seen_at, options_.person_radius_m});
  }
  return discs;
}

}  // namespace omninav::mapping
