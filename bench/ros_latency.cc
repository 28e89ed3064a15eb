// Latency over ROS transport: a simulated lab log with stereo at 10 Hz is played into
// omninav_node (its own roscore on a free port; the node in its own process, as on a robot)
// in real time; for every scan, the wall time from publishing it to receiving the node's
// cmd_vel. Printed beside the in-process full cycle of the same records (the Navigator's
// stereo updates since the previous scan plus the scan's ego-motion, map update and
// planning), measured in this process on the same machine. One core is enough for the node;
// run with nothing else busy.
//
// Usage: build/bench/ros_latency [--seed N] [--seconds S (default 40)]

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <stereo_msgs/DisparityImage.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <vector>

#include "bag_messages.h"
#include "omninav/io/record_source.h"
#include "omninav/nav/navigate.h"
#include "omninav/nav/navigator.h"
#include "omninav/rosnode/ros_master.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"

namespace fs = std::filesystem;
using namespace omninav;

namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

std::vector<Record> LabRecords(uint64_t seed, double seconds, const fs::path& dir,
                               SensorConfig* sensors) {
  const sim::World world =
      sim::LoadWorld(std::string(OMNINAV_SOURCE_DIR) + "/data/worlds/lab.yaml");
  SimulatorOptions so;
  so.seed = seed;
  so.stereo_rate_hz = 10.0;
  sim::SimulateLog(world, SensorConfig{}, so, (dir / "log").string(), true);
  auto source = io::OpenLog((dir / "log").string());
  *sensors = source->sensors();
  std::vector<Record> records;
  while (auto r = source->Next()) {
    if (RecordTime(*r) > seconds) break;
    if (!std::holds_alternative<TruthRecord>(*r)) records.push_back(*r);
  }
  return records;
}

// The in-process full cycle per scan (ms).
std::vector<double> InProcess(const std::vector<Record>& records, const SensorConfig& sensors,
                              const Eigen::Vector2d& goal) {
  nav::NavigatorOptions options = nav::NavOptionsFrom(Config{});
  options.goal = goal;
  nav::Navigator navigator(sensors, options, Pose2());
  std::vector<double> cycles;
  double stereo_ms = 0.0;
  for (const Record& r : records) {
    if (const auto* o = std::get_if<OdomRecord>(&r)) navigator.AddOdometry(*o);
    if (const auto* s = std::get_if<StereoRecord>(&r)) stereo_ms += navigator.AddStereo(*s);
    if (const auto* l = std::get_if<LaserRecord>(&r)) {
      cycles.push_back(navigator.AddScan(*l).ms + stereo_ms);
      stereo_ms = 0.0;
    }
  }
  return cycles;
}

}  // namespace

int main(int argc, char** argv) {
  uint64_t seed = 1;
  double seconds = 40.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
  }
  const fs::path work = fs::temp_directory_path() / ("ros_latency." + std::to_string(getpid()));
  fs::create_directories(work);
  SensorConfig sensors;
  const std::vector<Record> records = LabRecords(seed, seconds, work, &sensors);
  const Eigen::Vector2d goal(17.5, 0.0);
  const std::vector<double> in_process = InProcess(records, sensors, goal);

  std::vector<double> latency;
  {
    rosnode::RosMaster master(work.string());
    int ros_argc = 1;
    char name[] = "ros_latency";
    char* ros_argv[] = {name, nullptr};
    ros::init(ros_argc, ros_argv, "ros_latency", ros::init_options::NoSigintHandler);
    for (int i = 0; i < 300 && !ros::master::check(); ++i) usleep(100000);
    if (!ros::master::check()) {
      std::fprintf(stderr, "ros_latency: roscore did not come up\n");
      return 1;
    }
    rosnode::ChildProcess node({OMNINAV_NODE});
    ros::NodeHandle nh;
    std::mutex mu;
    std::deque<double> sent;  // wall times of the scans not yet answered
    std::string status;
    ros::Subscriber cmd_sub = nh.subscribe<geometry_msgs::Twist>(
        "/cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr&) {
          const double now = ros::WallTime::now().toSec();
          std::lock_guard<std::mutex> lock(mu);
          if (sent.empty()) return;
          latency.push_back(1e3 * (now - sent.front()));
          sent.pop_front();
        });
    ros::Subscriber status_sub = nh.subscribe<std_msgs::String>(
        "omninav/status", 10, [&](const std_msgs::String::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mu);
          status = m->data;
        });
    ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("/scan", 10);
    ros::Publisher stereo_pub = nh.advertise<stereo_msgs::DisparityImage>("/stereo/disparity", 2);
    ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/odom", 50);
    ros::Publisher goal_pub =
        nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
    ros::AsyncSpinner spinner(1);
    spinner.start();
    geometry_msgs::PoseStamped g;
    g.header.frame_id = "map";
    g.pose.position.x = goal.x();
    g.pose.orientation.w = 1.0;
    for (int i = 0; i < 100; ++i) {
      goal_pub.publish(g);
      {
        std::lock_guard<std::mutex> lock(mu);
        if (status == "driving" && scan_pub.getNumSubscribers() > 0 &&
            stereo_pub.getNumSubscribers() > 0 && odom_pub.getNumSubscribers() > 0) {
          break;
        }
      }
      ros::WallDuration(0.1).sleep();
    }
    // Real time from here: each record at its time, stamped 1 s on (ROS's 0 is "no stamp").
    const ros::WallTime wall0 = ros::WallTime::now();
    for (const Record& r : records) {
      const double t = RecordTime(r);
      ros::WallTime::sleepUntil(wall0 + ros::WallDuration(t));
      const ros::Time stamp(1.0 + t);
      if (const auto* o = std::get_if<OdomRecord>(&r)) {
        nav_msgs::Odometry m = io::EncodeOdometry(*o, "odom", "base_link");
        m.header.stamp = stamp;
        odom_pub.publish(m);
      } else if (const auto* s = std::get_if<StereoRecord>(&r)) {
        stereo_msgs::DisparityImage m = io::EncodeDisparity(*s, sensors.stereo, "stereo");
        m.header.stamp = m.image.header.stamp = stamp;
        stereo_pub.publish(m);
      } else if (const auto* l = std::get_if<LaserRecord>(&r)) {
        sensor_msgs::LaserScan m = io::EncodeScan(*l, sensors.lrf, "laser");
        m.header.stamp = stamp;
        {
          std::lock_guard<std::mutex> lock(mu);
          sent.push_back(ros::WallTime::now().toSec());
        }
        scan_pub.publish(m);
      }
    }
    ros::WallDuration(0.5).sleep();
    spinner.stop();
    ros::shutdown();
  }
  fs::remove_all(work);
  std::printf(
      "lab seed %llu, %.0f s, stereo 10 Hz, LRF 10 Hz (one process each side, this machine)\n",
      static_cast<unsigned long long>(seed), seconds);
  std::printf("%-52s %8s %8s %8s\n", "", "median", "p95", "n");
  std::printf("%-52s %7.2f  %7.2f  %8zu\n", "scan published -> cmd_vel received (ROS, ms)",
              Percentile(latency, 0.5), Percentile(latency, 0.95), latency.size());
  std::printf("%-52s %7.2f  %7.2f  %8zu\n", "in-process full cycle (stereo since scan + scan, ms)",
              Percentile(in_process, 0.5), Percentile(in_process, 0.95), in_process.size());
  return 0;
}
