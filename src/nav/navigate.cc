#include "omninav/nav/navigate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "omninav/io/atomic_output.h"
#include "omninav/io/log_writer.h"
#include "omninav/nav/navigator.h"
#include "omninav/sim/path_follower.h"  // IntegrateUnicycle
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"

namespace omninav::nav {
namespace {

using Clock = std::chrono::steady_clock;

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

bool InsideBox(const std::vector<Eigen::Vector2d>& c, const Eigen::Vector2d& p) {
  for (size_t k = 0; k < c.size(); ++k) {
    const Eigen::Vector2d e = c[(k + 1) % c.size()] - c[k];
    const Eigen::Vector2d q = p - c[k];
    if (e.x() * q.y() - e.y() * q.x() < 0) return false;  // counter-clockwise corners
  }
  return true;
}

// The simulated closed loop: the world's sensors feed the navigator at their rates, its
// command moves the true robot, and the outcome is judged on the truth after each step.
class SimulatedLoop {
 public:
  SimulatedLoop(const sim::World& world, const SensorConfig& sensors, const NavOptions& options)
      : world_(world),
        sensors_(sensors),
        options_(options),
        so_(options.simulator),
        caster_(world),  // its walkers move with the sensors' times
        lrf_(caster_, sensors.lrf, so_, options.seed * 4 + 1),
        stereo_(caster_, sensors.stereo, so_, options.seed * 4 + 2),
        odometry_(world.start, so_, options.seed * 4 + 3),
        robot_(sensors, options, world.start),
        truth_(world.start) {
    if (options.record_dir.empty()) return;
    staged_ = std::make_unique<io::StagedDirectory>(options.record_dir, options.overwrite);
    writer_ = std::make_unique<io::LogWriter>(staged_->path(), sensors);
    writer_->Comment("omninav navigate in world '" + world.name + "', seed " +
                     std::to_string(options.seed));
  }

  NavResult Run() {
    const double dt = so_.step_s;
    const auto wall0 = Clock::now();
    for (long step = 0;; ++step) {
      const double t = step * dt;
      SensorsDueAt(t);
      if (Judge(t)) break;
      if (options_.realtime) {
        std::this_thread::sleep_until(
            wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)));
      }
      Move(dt);
    }
    result_.final_xy = truth_.translation();
    result_.movers = robot_.map().movers().Summary().movers;
    if (writer_) {
      writer_->Close();
      staged_->Commit();
    }
    return result_;
  }

 private:
  // Odometry, a stereo frame and a scan when each is due at t; a scan runs a cycle.
  void SensorsDueAt(double t) {
    if (t + 1e-9 >= next_odom_ / so_.odom_rate_hz) {
      ++next_odom_;
      const OdomRecord odom{t, odometry_.odom_T_robot()};
      robot_.AddOdometry(odom);
      if (writer_) {
        writer_->Write(odom);
        writer_->Write(TruthRecord{t, truth_});
      }
    }
    if (sensors_.has_stereo &&
        t + 1e-9 >= so_.stereo_time_offset_s + next_stereo_ / so_.stereo_rate_hz) {
      ++next_stereo_;
      caster_.SetTime(t);
      const StereoRecord frame = stereo_.Frame(t, truth_);
      result_.stereo_ms.push_back(robot_.AddStereo(frame, truth_));
      stereo_since_cycle_ += result_.stereo_ms.back();
      if (writer_) writer_->Write(frame);
    }
    if (t + 1e-9 >= so_.lrf_time_offset_s + next_lrf_ / so_.lrf_rate_hz) {
      ++next_lrf_;
      caster_.SetTime(t);
      const LaserRecord scan = lrf_.Scan(t, truth_);
      if (writer_) writer_->Write(scan);
      Cycle(scan, t);
    }
  }

  void Cycle(const LaserRecord& scan, double t) {
    const CycleResult c = robot_.AddScan(scan, truth_);
    cmd_ = {c.command.v_mps, c.command.omega_radps};
    if (c.unreachable) result_.outcome = NavOutcome::kUnreachable;
    ++result_.cycles;
    result_.cycles_slowed_by_mover += c.slowed_by_mover;
    result_.max_lateral_sigma_m = std::max(result_.max_lateral_sigma_m, c.spread.lateral_sigma_m);
    result_.cycle_ms.push_back(c.ms);
    result_.full_cycle_ms.push_back(c.ms + stereo_since_cycle_);
    stereo_since_cycle_ = 0.0;
    if (options_.on_cycle) {
      CycleView view;
      view.map = &robot_.map();
      view.window = robot_.map().Window(c.world_T_robot);
      view.world_T_robot = c.world_T_robot;
      view.path = c.path;
      view.goal = options_.goal;
      view.v_mps = cmd_.v_mps;
      view.omega_radps = cmd_.omega_rps;
      view.time_s = t;
      options_.on_cycle(view);
    }
    if (options_.progress) options_.progress(t);
  }

  // The outcome so far, judged on the truth; true when the run has one.
  bool Judge(double t) {
    const double clearance_now =
        DistanceToObstacles(world_, truth_.translation(), sensors_.robot.height_m) -
        options_.limits.radius_m;
    result_.min_clearance_m = std::min(result_.min_clearance_m, clearance_now);
    if (clearance_now <= 0.0) result_.outcome = NavOutcome::kCollision;
    // Walkers: a collision is the robot's when it drives towards the walker it meets (one
    // that walks into a robot standing or backing away is not).
    const Eigen::Vector2d heading(std::cos(truth_.theta), std::sin(truth_.theta));
    for (const sim::Walker& w : world_.walkers) {
      const Eigen::Vector2d to = w.At(t) - truth_.translation();
      const double gap = to.norm() - w.radius_m - options_.limits.radius_m;
      result_.min_walker_clearance_m = std::min(result_.min_walker_clearance_m.value_or(gap), gap);
      if (gap <= 0.0 && cmd_.v_mps * heading.dot(to) > 0.0)
        result_.outcome = NavOutcome::kCollision;
    }
    if ((truth_.translation() - options_.goal).norm() <= options_.goal_tolerance_m) {
      result_.outcome = NavOutcome::kReached;
    }
    if (result_.outcome == NavOutcome::kNone && t >= options_.time_limit_s) {
      result_.outcome = NavOutcome::kTimeout;
    };
    if (result_.outcome == NavOutcome::kNone) return false;
    result_.time_s = t;
    return true;
  }

  // Physics: the last command over one step.
  void Move(double dt) {
    const Pose2 next = sim::IntegrateUnicycle(truth_, cmd_, dt);
    odometry_.Step(truth_, next);
    result_.path_length_m += (next.translation() - truth_.translation()).norm();
    truth_ = next;
  }

  const sim::World& world_;
  const SensorConfig& sensors_;
  const NavOptions& options_;
  const SimulatorOptions& so_;
  sim::RayCaster caster_;
  sim::LrfSimulator lrf_;
  sim::StereoSimulator stereo_;
  sim::OdometrySimulator odometry_;
  Navigator robot_;
  std::unique_ptr<io::StagedDirectory> staged_;
  std::unique_ptr<io::LogWriter> writer_;
  NavResult result_;
  Pose2 truth_;
  sim::Twist cmd_;
  double stereo_since_cycle_ = 0.0;
  long next_odom_ = 0, next_lrf_ = 0, next_stereo_ = 0;
};

}  // namespace

double DistanceToObstacles(const sim::World& world, const Eigen::Vector2d& p,
                           double robot_height_m) {
  double best = 1e9;
  for (const sim::WorldObject& o : world.objects) {
    if (o.z_min_m >= robot_height_m) continue;  // entirely above the robot
    if (o.type == sim::WorldObject::Type::kCylinder) {
      best = std::min(best, std::max(0.0, (p - o.center).norm() - o.radius_m));
    } else {
      const std::vector<Eigen::Vector2d> c = sim::BoxCorners(o);
      if (InsideBox(c, p)) return 0.0;
      for (size_t k = 0; k < c.size(); ++k) {
        best = std::min(best, SegmentDistance(p, c[k], c[(k + 1) % c.size()]));
      }
    }
  }
  return best;
}

NavOptions NavOptionsFrom(const Config& config) {
  NavOptions o;
  o.mapping = config.mapping;
  o.simulator = config.simulator;
  o.egomotion = config.egomotion.estimator;
  // A robot has its odometry: fused (and taken along a corridor's unobservable direction)
  // unless the configuration says none.
  o.egomotion.odometry =
      egomotion::ResolveOdometry(o.egomotion.odometry, egomotion::TrackingSite::kRobot);
  o.limits = config.planning.robot;
  o.planner = config.planning.planner;
  o.speed = config.planning.speed;
  static_cast<NavigationOptions&>(o) = config.planning.navigation;
  return o;
}

NavResult Navigate(const sim::World& world, const SensorConfig& sensors,
                   const NavOptions& options) {
  return SimulatedLoop(world, sensors, options).Run();
}

}  // namespace omninav::nav

namespace omninav {
template <>
const EnumNames<nav::NavOutcome>& NamesOf() {
  using nav::NavOutcome;
  static const EnumNames<NavOutcome> names{{NavOutcome::kNone, "none"},
                                           {NavOutcome::kReached, "reached"},
                                           {NavOutcome::kCollision, "collision"},
                                           {NavOutcome::kTimeout, "timeout"},
                                           {NavOutcome::kUnreachable, "unreachable"}};
  return names;
}
}  // namespace omninav
