// omninav_sim_node (rosnode/nodes.h): the simulator of `omninav navigate --world` as a ROS
// node, the time source of a closed loop over real ROS transport.

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <stereo_msgs/DisparityImage.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "bag_messages.h"
#include "node_setup.h"
#include "omninav/core/errors.h"
#include "omninav/nav/navigate.h"
#include "omninav/rosnode/nodes.h"
#include "omninav/sim/path_follower.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/sim/world_io.h"

namespace omninav::rosnode {
namespace {

// ROS treats a zero stamp as "none": the simulated clock starts at this many seconds.
constexpr double kEpochS = 1.0;

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, const sim::World& world, const Config& config,
          const SensorConfig& sensors, uint64_t seed, double rate)
      : nh_(nh),
        world_(world),
        ros_(config.ros),
        so_(config.simulator),
        sensors_(sensors),
        rate_(rate),
        caster_(world_),
        lrf_(caster_, sensors_.lrf, so_, seed * 4 + 1),
        stereo_(caster_, sensors_.stereo, so_, seed * 4 + 2),
        odometry_(world_.start, so_, seed * 4 + 3),
        truth_(world_.start),
        radius_m_(config.planning.robot.radius_m) {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>(ros_.scan_topic, 10);
    stereo_pub_ = nh_.advertise<stereo_msgs::DisparityImage>(ros_.disparity_topic, 5);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>(ros_.odom_topic, 50);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>(ros_.tf_topic, 100);
    tf_static_pub_ = nh_.advertise<tf2_msgs::TFMessage>(ros_.tf_static_topic, 1, /*latch=*/true);
    clearance_pub_ = nh_.advertise<std_msgs::Float64>("omninav_sim/clearance", 50);
    cmd_sub_ = nh_.subscribe(ros_.cmd_vel_topic, 5, &SimNode::OnCommand, this);
    pause_sub_ = nh_.subscribe("omninav_sim/pause_scan", 1, &SimNode::OnPause, this);
  }

  // Steps the simulation, paced to `rate` simulated seconds per wall second, until ROS
  // shuts down.
  void Run() {
    PublishMounts();
    const double dt = so_.step_s;
    const ros::WallTime wall0 = ros::WallTime::now();
    long next_odom = 0, next_lrf = 0, next_stereo = 0;
    for (long step = 0; ros::ok(); ++step) {
      const double t = step * dt;
      const ros::Time stamp(kEpochS + t);
      rosgraph_msgs::Clock clock;
      clock.clock = stamp;
      clock_pub_.publish(clock);
      if (t + 1e-9 >= next_odom / so_.odom_rate_hz) {
        ++next_odom;
        PublishOdometry(stamp);
      }
      caster_.SetTime(t);  // the walkers move with the sensors' time
      if (sensors_.has_stereo &&
          t + 1e-9 >= so_.stereo_time_offset_s + next_stereo / so_.stereo_rate_hz) {
        ++next_stereo;
        stereo_msgs::DisparityImage d =
            io::EncodeDisparity(stereo_.Frame(t, truth_), sensors_.stereo, ros_.camera_frame);
        d.header.stamp = d.image.header.stamp = stamp;
        stereo_pub_.publish(d);
      }
      if (t + 1e-9 >= so_.lrf_time_offset_s + next_lrf / so_.lrf_rate_hz) {
        ++next_lrf;
        if (!paused_) {
          sensor_msgs::LaserScan scan =
              io::EncodeScan(lrf_.Scan(t, truth_), sensors_.lrf, ros_.laser_frame);
          scan.header.stamp = stamp;
          scan_pub_.publish(scan);
        }
      }
      std_msgs::Float64 clearance;
      clearance.data =
          nav::DistanceToObstacles(world_, truth_.translation(), sensors_.robot.height_m) -
          radius_m_;
      clearance_pub_.publish(clearance);
      ros::WallTime::sleepUntil(wall0 + ros::WallDuration((t + dt) / rate_));
      ros::spinOnce();
      // Physics: the last command, as the simulated closed loop integrates it.
      sim::Twist cmd;
      {
        std::lock_guard<std::mutex> lock(mu_);
        cmd = cmd_;
      }
      const Pose2 next = sim::IntegrateUnicycle(truth_, cmd, dt);
      odometry_.Step(truth_, next);
      truth_ = next;
    }
  }

 private:
  void OnCommand(const geometry_msgs::Twist::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mu_);
    cmd_ = {msg->linear.x, msg->angular.z};
  }
  void OnPause(const std_msgs::Bool::ConstPtr& msg) { paused_ = msg->data; }

  void PublishOdometry(const ros::Time& stamp) {
    nav_msgs::Odometry odom = io::EncodeOdometry(OdomRecord{0.0, odometry_.odom_T_robot()},
                                                 ros_.odom_frame, ros_.base_frame);
    odom.header.stamp = stamp;
    odom_pub_.publish(odom);
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(io::EncodeTransformStamped(odometry_.odom_T_robot(), 0.0, stamp.toSec(),
                                                       ros_.odom_frame, ros_.base_frame));
    tf.transforms.push_back(io::EncodeTransformStamped(truth_, 0.0, stamp.toSec(),
                                                       ros_.truth_parent_frame, ros_.truth_frame));
    tf_pub_.publish(tf);
  }

  void PublishMounts() {
    tf2_msgs::TFMessage tf;
    const Mount& l = sensors_.lrf.mount;
    const Mount& c = sensors_.stereo.mount;
    tf.transforms.push_back(
        io::EncodeTransformStamped(l.planar(), l.z, kEpochS, ros_.base_frame, ros_.laser_frame));
    tf.transforms.push_back(
        io::EncodeTransformStamped(c.planar(), c.z, kEpochS, ros_.base_frame, ros_.camera_frame));
    tf_static_pub_.publish(tf);
  }

  ros::NodeHandle nh_;
  sim::World world_;
  RosOptions ros_;
  SimulatorOptions so_;
  SensorConfig sensors_;
  double rate_;
  sim::RayCaster caster_;
  sim::LrfSimulator lrf_;
  sim::StereoSimulator stereo_;
  sim::OdometrySimulator odometry_;
  Pose2 truth_;
  double radius_m_;
  std::mutex mu_;
  sim::Twist cmd_;
  std::atomic<bool> paused_{false};
  ros::Publisher clock_pub_, scan_pub_, stereo_pub_, odom_pub_, tf_pub_, tf_static_pub_;
  ros::Publisher clearance_pub_;
  ros::Subscriber cmd_sub_, pause_sub_;
};

}  // namespace

int RunSimNode(int argc, char** argv) {
  ros::init(argc, argv, "omninav_sim_node");
  ros::NodeHandle nh, pnh("~");
  std::string world_path;
  int seed = 1;
  double rate = 1.0;
  pnh.param<std::string>("world", world_path, "");
  pnh.param("seed", seed, 1);
  pnh.param("rate", rate, 1.0);
  return RunGuarded("omninav_sim_node", [&] {
    if (world_path.empty()) {
      throw InputError("omninav_sim_node", "no ~world parameter (world YAML)");
    }
    if (!(rate > 0.0)) throw InputError("omninav_sim_node", "~rate must be > 0");
    const NodeFiles files = LoadNodeFiles(pnh);
    SimNode node(nh, sim::LoadWorld(world_path), files.config, files.sensors,
                 static_cast<uint64_t>(seed), rate);
    node.Run();
  });
}

}  // namespace omninav::rosnode
