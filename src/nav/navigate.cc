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
  o.egomotion.odometry = egomotion::ResolveOdometry(o.egomotion.odometry, /*on_robot=*/true);
  o.limits = config.planning.robot;
  o.planner = config.planning.planner;
  o.speed = config.planning.speed;
  static_cast<NavigationOptions&>(o) = config.planning.navigation;
  return o;
}

NavResult Navigate(const sim::World& world, const SensorConfig& sensors,
                   const NavOptions& options) {
  const SimulatorOptions& so = options.simulator;
  sim::RayCaster caster(world);  // its walkers move with the sensors' times
  sim::LrfSimulator lrf(caster, sensors.lrf, so, options.seed * 4 + 1);
  sim::StereoSimulator stereo(caster, sensors.stereo, so, options.seed * 4 + 2);
  sim::OdometrySimulator odometry(world.start, so, options.seed * 4 + 3);
  Navigator robot(sensors, options, world.start);
  std::unique_ptr<io::StagedDirectory> staged;
  std::unique_ptr<io::LogWriter> writer;
  if (!options.record_dir.empty()) {
    staged = std::make_unique<io::StagedDirectory>(options.record_dir, options.overwrite);
    writer = std::make_unique<io::LogWriter>(staged->path(), sensors);
    writer->Comment("omninav navigate in world '" + world.name + "', seed " +
                    std::to_string(options.seed));
  }

  NavResult result;
  const double dt = so.step_s;
  const auto wall0 = Clock::now();
  Pose2 truth = world.start;
  sim::Twist cmd;
  double stereo_since_cycle = 0.0;
  long next_odom = 0, next_lrf = 0, next_stereo = 0;
  for (long step = 0;; ++step) {
    const double t = step * dt;
    // Sensors due at t.
    if (t + 1e-9 >= next_odom / so.odom_rate_hz) {
      ++next_odom;
      const OdomRecord odom{t, odometry.odom_T_robot()};
      robot.AddOdometry(odom);
      if (writer) {
        writer->Write(odom);
        writer->Write(TruthRecord{t, truth});
      }
    }
    if (sensors.has_stereo &&
        t + 1e-9 >= so.stereo_time_offset_s + next_stereo / so.stereo_rate_hz) {
      ++next_stereo;
      caster.SetTime(t);
      const StereoRecord frame = stereo.Frame(t, truth);
      result.stereo_ms.push_back(robot.AddStereo(frame, truth));
      stereo_since_cycle += result.stereo_ms.back();
      if (writer) writer->Write(frame);
    }
    if (t + 1e-9 >= so.lrf_time_offset_s + next_lrf / so.lrf_rate_hz) {
      ++next_lrf;
      caster.SetTime(t);
      const LaserRecord scan = lrf.Scan(t, truth);
      if (writer) writer->Write(scan);
      const CycleResult c = robot.AddScan(scan, truth);
      cmd = {c.command.v_mps, c.command.omega_radps};
      if (c.unreachable) result.outcome = "unreachable";
      ++result.cycles;
      result.cycles_slowed_by_mover += c.slowed_by_mover;
      result.max_lateral_sigma_m = std::max(result.max_lateral_sigma_m, c.spread.lateral_sigma_m);
      result.cycle_ms.push_back(c.ms);
      result.full_cycle_ms.push_back(c.ms + stereo_since_cycle);
      stereo_since_cycle = 0.0;
      if (options.on_cycle) {
        CycleView view;
        view.map = &robot.map();
        view.window = robot.map().Window(c.world_T_robot);
        view.world_T_robot = c.world_T_robot;
        view.path = c.path;
        view.goal = options.goal;
        view.v_mps = cmd.v_mps;
        view.omega_radps = cmd.omega_rps;
        view.time_s = t;
        options.on_cycle(view);
      }
      if (options.progress) options.progress(t);
    }
    // Outcomes, judged on the truth.
    const double clearance_now =
        DistanceToObstacles(world, truth.translation(), sensors.robot.height_m) -
        options.limits.radius_m;
    result.min_clearance_m = std::min(result.min_clearance_m, clearance_now);
    if (clearance_now <= 0.0) result.outcome = "collision";
    // Walkers: a collision is the robot's when it drives towards the walker it meets (one
    // that walks into a robot standing or backing away is not).
    const Eigen::Vector2d heading(std::cos(truth.theta), std::sin(truth.theta));
    for (const sim::Walker& w : world.walkers) {
      const Eigen::Vector2d to = w.At(t) - truth.translation();
      const double gap = to.norm() - w.radius_m - options.limits.radius_m;
      result.min_walker_clearance_m = std::min(result.min_walker_clearance_m.value_or(gap), gap);
      if (gap <= 0.0 && cmd.v_mps * heading.dot(to) > 0.0) result.outcome = "collision";
    }
    if ((truth.translation() - options.goal).norm() <= options.goal_tolerance_m) {
      result.outcome = "reached";
    }
    if (result.outcome.empty() && t >= options.time_limit_s) result.outcome = "timeout";
    if (!result.outcome.empty()) {
      result.time_s = t;
      break;
    }
    if (options.realtime) {
      const auto due =
          wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
      std::this_thread::sleep_until(due);
    }
    // Physics.
    const Pose2 next = sim::IntegrateUnicycle(truth, cmd, dt);
    odometry.Step(truth, next);
    result.path_length_m += (next.translation() - truth.translation()).norm();
    truth = next;
  }
  result.final_xy = truth.translation();
  result.movers = robot.map().movers().Summary().movers;
  if (writer) {
    writer->Close();
    staged->Commit();
  }
  return result;
}

}  // namespace omninav::nav
