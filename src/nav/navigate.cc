#include "omninav/nav/navigate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "omninav/egomotion/tracker.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/log_writer.h"
#include "omninav/mapping/map_builder.h"
#include "omninav/mapping/map_export.h"
#include "omninav/planning/clearance_map.h"
#include "omninav/sim/path_follower.h"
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

NavResult Navigate(const sim::World& world, const SensorConfig& sensors,
                   const NavOptions& options) {
  const SimulatorOptions& so = options.simulator;
  const sim::RayCaster caster(world);
  sim::LrfSimulator lrf(caster, sensors.lrf, so, options.seed * 4 + 1);
  sim::StereoSimulator stereo(caster, sensors.stereo, so, options.seed * 4 + 2);
  sim::OdometrySimulator odometry(world.start, so, options.seed * 4 + 3);
  mapping::MapBuilder map(options.mapping, sensors);
  egomotion::EgoMotionTracker tracker(sensors.lrf, options.egomotion, world.start);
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
  const double robot_radius = options.limits.radius_m;
  Pose2 truth = world.start;
  // The robot's own pose (ego-motion, odometry or truth) at the last scan, and odometry then,
  // so that stereo frames between scans are placed by odometry's increment.
  Pose2 estimate = world.start, odom_at_estimate = odometry.odom_T_robot();
  sim::Twist cmd;
  double current_v = 0.0;
  bool egomotion_doubtful = false;
  double no_path_since = -1.0;
  double best_to_goal = 1e300, best_since = 0.0;
  double stereo_since_cycle = 0.0;
  long next_odom = 0, next_lrf = 0, next_stereo = 0;
  long step = 0;
  for (;; ++step) {
    const double t = step * dt;
    const Pose2 odom = odometry.odom_T_robot();
    auto robot_pose = [&] { return estimate * Between(odom_at_estimate, odom); };
    // Sensors due at t.
    if (t + 1e-9 >= next_odom / so.odom_rate_hz) {
      ++next_odom;
      if (writer) {
        writer->Write(OdomRecord{t, odom});
        writer->Write(TruthRecord{t, truth});
      }
    }
    if (sensors.has_stereo &&
        t + 1e-9 >= so.stereo_time_offset_s + next_stereo / so.stereo_rate_hz) {
      ++next_stereo;
      const auto t0 = Clock::now();
      StereoRecord frame = stereo.Frame(t, truth);
      const Pose2 at = options.pose == NavPose::kTruth ? truth : robot_pose();
      map.InsertStereo(frame.disparity, at);
      result.stereo_ms.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      stereo_since_cycle += result.stereo_ms.back();
      if (writer) writer->Write(frame);
    }
    if (t + 1e-9 >= so.lrf_time_offset_s + next_lrf / so.lrf_rate_hz) {
      ++next_lrf;
      const LaserRecord scan = lrf.Scan(t, truth);
      if (writer) writer->Write(scan);
      const auto t0 = Clock::now();
      const auto e = tracker.AddScan(scan, odom);
      switch (options.pose) {
        case NavPose::kEgomotion:
          estimate = tracker.world_T_robot();
          break;
        case NavPose::kOdometry:
          estimate = odom;  // the simulated odometry starts at the world start
          break;
        case NavPose::kTruth:
          estimate = truth;
          break;
      }
      odom_at_estimate = odom;
      egomotion_doubtful =
          e && (e->degenerate || e->disagreement_m > options.egomotion.disagreement_m ||
                e->disagreement_rad > options.egomotion.disagreement_rad);
      map.InsertScan(scan, estimate);
      // Plan on the robot-centred window of the free-space map.
      io::GrayMap free_space = mapping::FreeSpaceImage(map, map.Window(estimate));
      // The robot stands on its own footprint: free, whatever the map says of it (the
      // sensors do not see under the robot, or right behind it) - else no path could start.
      const double own = options.limits.radius_m + options.limits.margin_m + 0.05;
      for (int iy = 0; iy < free_space.height; ++iy) {
        for (int ix = 0; ix < free_space.width; ++ix) {
          const Eigen::Vector2d c(free_space.origin_x_m + (ix + 0.5) * free_space.resolution_m,
                                  free_space.origin_y_m + (iy + 0.5) * free_space.resolution_m);
          uint8_t& v = free_space.cell(ix, iy);
          if ((c - estimate.translation()).norm() <= own) {
            v = io::GrayMap::kFree;
          }
        }
      }
      const planning::ClearanceMap clearance(free_space);
      const auto path =
          planning::PlanTwoArcs(clearance, estimate, options.goal, options.limits, options.planner);
      // Progress towards the goal: none for look_around_timeout_s (boxed in, or circling in
      // front of a wall) is unreachable, as is no path at all for that long.
      const double to_goal = (estimate.translation() - options.goal).norm();
      if (to_goal < best_to_goal - 0.1) {
        best_to_goal = to_goal;
        best_since = t;
      } else if (t - best_since > options.look_around_timeout_s) {
        result.outcome = "unreachable";
      }
      if (path) {
        no_path_since = -1.0;
        planning::SpeedInputs in;
        in.free_distance_m = planning::FreeDistance(clearance, *path, options.limits);
        in.curvature_per_m = path->first.curvature_per_m;
        in.current_speed_mps = current_v;
        in.unknown_distance_m = 1e9;
        for (const Pose2& p : path->samples) {
          in.unknown_distance_m =
              std::min(in.unknown_distance_m, clearance.ToUnknown(p.translation()));
        }
        in.egomotion_doubtful = options.pose == NavPose::kEgomotion && egomotion_doubtful;
        in.dt_s = 1.0 / so.lrf_rate_hz;
        const planning::Command c = planning::SpeedCommand(in, options.limits);
        cmd = {c.v_mps, c.omega_radps};
      } else {
        // No admissible path: stop and look around.
        if (no_path_since < 0) no_path_since = t;
        cmd = {0.0, options.look_around_rate_radps};
        if (t - no_path_since > options.look_around_timeout_s) {
          result.outcome = "unreachable";
        }
      }
      current_v = cmd.v_mps;
      ++result.cycles;
      result.cycle_ms.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      result.full_cycle_ms.push_back(result.cycle_ms.back() + stereo_since_cycle);
      stereo_since_cycle = 0.0;
      // The view is drawn outside the cycle's timing.
      if (options.on_cycle) {
        CycleView view;
        view.map = &map;
        view.window = map.Window(estimate);
        view.world_T_robot = estimate;
        if (path) {
          for (const Pose2& p : path->samples) view.path.push_back(p.translation());
        }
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
        DistanceToObstacles(world, truth.translation(), sensors.robot.height_m) - robot_radius;
    result.min_clearance_m = std::min(result.min_clearance_m, clearance_now);
    if (clearance_now <= 0.0) result.outcome = "collision";
    if ((truth.translation() - options.goal).norm() <= options.goal_tolerance_m) {
      result.outcome = "reached";
    }
    if (result.outcome.empty() && t >= options.time_limit_s) result.outcome = "timeout";
    if (!result.outcome.empty()) {
      result.time_s = t;
      break;
    }
    // Physics.
    const Pose2 next = sim::IntegrateUnicycle(truth, cmd, dt);
    odometry.Step(truth, next);
    result.path_length_m += (next.translation() - truth.translation()).norm();
    truth = next;
  }
  result.final_xy = truth.translation();
  if (writer) {
    writer->Close();
    staged->Commit();
  }
  return result;
}

}  // namespace omninav::nav
