#include "omninav/egomotion/log_tracker.h"

#include <chrono>
#include <deque>
#include <optional>

#include "omninav/egomotion/tracker.h"

namespace omninav::egomotion {
namespace {

// A scan waits at most this long (of log) for the ODOM record after it.
constexpr double kOdometryWaitS = 1.0;

// The pass's state: the tracker, the graph and what they produced.
class Pass {
 public:
  Pass(const LrfConfig& lrf, const LogTrackOptions& options)
      : lrf_(lrf), options_(options), robot_T_lrf_(lrf.mount.planar()) {
    if (options.optimise) {
      graph_.emplace(options.graph, options.estimator.correlative, options.estimator.point_to_line);
    }
  }

  void Odometry(const OdomRecord& o) {
    r_.odometry.Add(o.time_s, o.odom_T_robot);
    while (!waiting_.empty() && waiting_.front().time_s <= o.time_s) Flush();
  }
  void Truth(const TruthRecord& t) { r_.truth.Add(t.time_s, t.world_T_robot); }
  void Scan(LaserRecord scan) {
    if (scan.time_s < options_.from_s || scan.time_s > options_.to_s) return;
    if (!start_) start_ = r_.truth.empty() ? Pose2() : r_.truth.poses().back().pose;
    waiting_.push_back(std::move(scan));
    while (!waiting_.empty() && waiting_.back().time_s - waiting_.front().time_s > kOdometryWaitS) {
      Flush();
    }
  }

  LogTrackResult Finish() {
    while (!waiting_.empty()) Flush();
    if (graph_) {
      graph_->Optimise();
      r_.graph = graph_->summary();
      for (size_t i = 0; i < times_.size(); ++i) {
        AddOnce(&r_.optimised, times_[i], graph_->poses()[i] * robot_T_lrf_.inverse());
      }
    }
    return std::move(r_);
  }

 private:
  // Tracks the oldest waiting scan with the odometry at its time.
  void Flush() {
    LaserRecord scan = std::move(waiting_.front());
    waiting_.pop_front();
    std::optional<Pose2> odom = r_.odometry.At(scan.time_s);
    if (!odom && !r_.odometry.empty()) odom = r_.odometry.poses().back().pose;
    if (!tracker_) tracker_.emplace(lrf_, options_.estimator, *start_);
    const auto t0 = std::chrono::steady_clock::now();
    const auto e = tracker_->AddScan(scan, odom);
    r_.ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++r_.scans;
    if (tracker_->scans() > 1) {
      ++r_.pairs;
      r_.failed += !e;
      if (e) {
        r_.degenerate += e->degenerate;
        r_.map_matched += e->map_matched;
        r_.disagreements += Disagrees(*e, options_.estimator);
      }
    }
    AddOnce(&r_.online, scan.time_s, tracker_->world_T_robot());
    if (options_.keep_scans && !r_.truth.empty()) {
      r_.scan_points.push_back(tracker_->last_scan()->points);
      r_.scan_times.push_back(scan.time_s);
    }
    if (graph_) {
      graph_->AddScan(*tracker_->last_scan(), tracker_->world_T_robot() * robot_T_lrf_,
                      tracker_->scans() == 1 ? 1.0
                      : e                    ? e->score
                                             : 0.0);
      times_.push_back(scan.time_s);
    }
    if (options_.progress) options_.progress(scan.time_s);
  }

  // Trajectories take one pose per time: a scan held at its predecessor's time is skipped.
  static void AddOnce(Trajectory* t, double time_s, const Pose2& pose) {
    if (t->empty() || time_s > t->poses().back().time_s) t->Add(time_s, pose);
  }

  LrfConfig lrf_;
  const LogTrackOptions& options_;
  Pose2 robot_T_lrf_;
  std::optional<Pose2> start_;
  std::optional<EgoMotionTracker> tracker_;
  std::optional<PoseGraph> graph_;
  std::deque<LaserRecord> waiting_;
  std::vector<double> times_;  // of the graph's nodes
  LogTrackResult r_;
};

}  // namespace

LogTrackResult TrackLog(io::RecordSource& source, const LogTrackOptions& options) {
  Pass pass(source.sensors().lrf, options);
  bool stopped = false;
  while (true) {
    if (options.stop && options.stop()) {
      stopped = true;
      break;
    }
    auto record = source.Next();
    if (!record) break;
    if (const auto* o = std::get_if<OdomRecord>(&*record)) pass.Odometry(*o);
    if (const auto* t = std::get_if<TruthRecord>(&*record)) pass.Truth(*t);
    if (auto* scan = std::get_if<LaserRecord>(&*record)) pass.Scan(std::move(*scan));
  }
  LogTrackResult r = pass.Finish();
  r.stopped = stopped;
  return r;
}

}  // namespace omninav::egomotion
