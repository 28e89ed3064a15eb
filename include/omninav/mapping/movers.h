#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"

namespace omninav::mapping {

class OccupancyMap;

// One tracked moving obstacle: a constant-velocity state, in the world frame.
struct Mover {
  int id = 0;
  Eigen::Vector2d position{0.0, 0.0};  // at time_s
  Eigen::Vector2d velocity{0.0, 0.0};
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  // of (x, y, vx, vy)
  double time_s = 0.0;                                   // of the last prediction
  double seen_s = 0.0;                                   // of the last detection
  double born_s = 0.0;
  double slow_since_s = -1.0;  // slower than MoverOptions::stationary_mps since (-1: not)
  Eigen::Vector2d born_at{0.0, 0.0};
  Eigen::Vector2d seen_at{0.0, 0.0};  // the filtered position at the last detection
  double length_m = 0.0;              // the way its filtered positions went
  int hits = 0;
  bool confirmed = false;  // it has moved: a mover, not a static thing seen anew

  Eigen::Vector2d At(double t) const { return position + velocity * (t - time_s); }
};

// A mover's footprint at some time: what the inserters keep out of the static layers and
// the planner keeps clear of.
struct MoverDisc {
  Eigen::Vector2d center{0.0, 0.0};
  double radius_m = 0.0;

  bool Contains(const Eigen::Vector2d& p) const {
    return (p - center).squaredNorm() <= radius_m * radius_m;
  }
  // How far along a ray from `origin` in the unit direction `dir` it enters the disc (0 when
  // the origin lies within it); nullopt when the ray misses it or it lies behind the origin.
  std::optional<double> Entry(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir) const {
    const Eigen::Vector2d c = center - origin;
    const double along = c.dot(dir);
    const double off2 = c.squaredNorm() - along * along;
    const double r2 = radius_m * radius_m;
    if (off2 > r2) return std::nullopt;
    const double half = std::sqrt(r2 - off2);  // half the chord the ray cuts through it
    if (along + half <= 0.0) return std::nullopt;
    return std::max(0.0, along - half);
  }
};

// What the tracker did, for reports.
struct MoverSummary {
  long tracks = 0;  // started
  long movers = 0;  // ... of which confirmed
  double longest_m = 0.0;
  double total_m = 0.0;  // the confirmed tracks' lengths, summed
};

// Moving obstacles from the LRF (issue 17; in the spirit of the paper's reference [7]):
// scan differencing against the static map, clustering, and tracking with a constant-velocity
// model. Each scan's returns are cut into clusters where consecutive returns are farther
// apart than cluster_gap_m; a person-sized cluster (at most max_extent_m, at least
// min_points returns) continues the track predicted nearest to it within gate_m, and one
// that continues none starts a track when most of its returns lie in cells the LRF layer
// holds free (something stands where the LRF saw through before). A track is a mover once
// detected confirm_hits times and moved confirm_move_m; one that is not within tentative_s,
// one unseen for lost_s and one standing for stationary_s is dropped (what stands is the
// static map's again).
class MoverTracker {
 public:
  MoverTracker(const MoverOptions& options, const LrfConfig& lrf, double resolution_m);

  // One scan at robot pose world_T_robot, against the map as it was before the scan.
  void Update(const LaserRecord& scan, const Pose2& world_T_robot, const OccupancyMap& map);

  // Per beam of the last scan: 1 where it hit a mover (a confirmed track: its return is no
  // static obstacle). A track not yet confirmed leaves its returns to the static map.
  const std::vector<uint8_t>& beams() const { return beams_; }
  // The scan with the returns on the movers' footprints, as predicted to its time from where
  // the robot is believed to be, made no-returns (for ego-motion, which runs before Update).
  LaserRecord WithoutMovers(const LaserRecord& scan, const Pose2& world_T_robot) const;
  // Every mover's footprint (person_radius_m + mask_margin_m) at time t.
  std::vector<MoverDisc> DiscsAt(double t) const;
  // The footprints the planner keeps clear of: each track where it is at time t and, for a
  // mover, where it will be over the next predict_s (every 0.25 s); one not seen in the last
  // scan also where it was last seen.
  std::vector<MoverDisc> PredictedFrom(double t) const;
  const std::vector<Mover>& tracks() const { return tracks_; }
  // The tracks so far, the live ones included.
  MoverSummary Summary() const;

 private:
  struct Cluster {
    int first = 0, last = 0;  // beams [first, last]
    Eigen::Vector2d center{0.0, 0.0};
    bool dynamic = false;
  };
  void FindClusters(const LaserRecord& scan, const Pose2& world_T_lrf, const OccupancyMap& map);
  bool InFreeCell(const Eigen::Vector2d& p, const OccupancyMap& map) const;
  void Predict(double t);
  std::vector<int> Associate() const;  // per cluster: the track it continues, or -1
  void Correct(Mover* m, const Eigen::Vector2d& z, double t);
  void StartTrack(const Eigen::Vector2d& at, double t);
  void Prune(double t);
  void Retire(const Mover& m);

  MoverOptions options_;
  LrfConfig lrf_;
  double resolution_m_;
  std::vector<Eigen::Vector2d> points_;  // the last scan's returns (world), per beam
  std::vector<uint8_t> valid_;
  std::vector<Cluster> clusters_;
  std::vector<uint8_t> beams_;
  std::vector<Mover> tracks_;
  MoverSummary retired_;  // the dropped tracks'
  int next_id_ = 1;
};

}  // namespace omninav::mapping
