// omninav_node (rosnode/nodes.h): the Navigator of `omninav navigate` over ROS topics.

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt32.h>
#include <stereo_msgs/DisparityImage.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "bag_messages.h"
#include "node_setup.h"
#include "omninav/mapping/height_tree.h"
#include "omninav/mapping/movers.h"
#include "omninav/nav/navigate.h"
#include "omninav/nav/navigator.h"
#include "omninav/rosnode/nodes.h"

namespace omninav::rosnode {
namespace {

// The cells of `block` as an OccupancyGrid (map_server's values: 0 free, 100 occupied, -1
// unknown; row 0 at the lowest y), a cell's value from `value`.
template <typename F>
nav_msgs::OccupancyGrid Grid(const mapping::CellBox& block, double res, const std::string& frame,
                             const ros::Time& stamp, F value) {
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = frame;
  g.header.stamp = stamp;
  g.info.resolution = static_cast<float>(res);
  g.info.width = static_cast<uint32_t>(block.width());
  g.info.height = static_cast<uint32_t>(block.height());
  g.info.origin.position.x = block.min.x * res;
  g.info.origin.position.y = block.min.y * res;
  g.info.origin.orientation.w = 1.0;
  g.data.resize(static_cast<size_t>(block.width()) * block.height());
  for (int iy = 0; iy < block.height(); ++iy) {
    for (int ix = 0; ix < block.width(); ++ix) {
      g.data[static_cast<size_t>(iy) * block.width() + ix] =
          value(mapping::CellIndex{block.min.x + ix, block.min.y + iy});
    }
  }
  return g;
}

int8_t Percent(double p, bool touched) {
  return touched ? static_cast<int8_t>(std::lround(100.0 * p)) : int8_t{-1};
}

enum class Status { kIdle, kDriving, kReached, kUnreachable, kSensorsStale };

const char* StatusName(Status s) {
  switch (s) {
    case Status::kIdle:
      return "idle";
    case Status::kDriving:
      return "driving";
    case Status::kReached:
      return "reached";
    case Status::kUnreachable:
      return "unreachable";
    case Status::kSensorsStale:
      return "sensors stale";
  }
  return "?";
}

class NavigationNode {
 public:
  NavigationNode(ros::NodeHandle nh, const Config& config, const SensorConfig& sensors)
      : nh_(nh), ros_(config.ros), sensors_(sensors) {
    nav::NavigatorOptions options = nav::NavOptionsFrom(config);
    navigator_ = std::make_unique<nav::Navigator>(sensors_, options, Pose2());
    goal_tolerance_m_ = options.goal_tolerance_m;
    scan_sub_ = nh_.subscribe(ros_.scan_topic, 5, &NavigationNode::OnScan, this);
    // Queue of one: a frame the node cannot take in time is replaced by the next one.
    ros::SubscribeOptions stereo = ros::SubscribeOptions::create<stereo_msgs::DisparityImage>(
        ros_.disparity_topic, 100,
        [this](const stereo_msgs::DisparityImage::ConstPtr& m) { OnDisparity(m); }, ros::VoidPtr(),
        &stereo_queue_);
    stereo_sub_ = nh_.subscribe(stereo);
    stereo_spinner_.start();
    odom_sub_ = nh_.subscribe(ros_.odom_topic, 50, &NavigationNode::OnOdometry, this);
    goal_sub_ = nh_.subscribe(ros_.goal_topic, 1, &NavigationNode::OnGoal, this);
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>(ros_.cmd_vel_topic, 1);
    path_pub_ = nh_.advertise<nav_msgs::Path>("omninav/path", 1);
    pose_pub_ = nh_.advertise<nav_msgs::Odometry>("omninav/odometry", 5);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>(ros_.tf_topic, 10);
    status_pub_ = nh_.advertise<std_msgs::String>("omninav/status", 1, /*latch=*/true);
    movers_pub_ = nh_.advertise<geometry_msgs::PoseArray>("omninav/movers", 5);
    dropped_pub_ = nh_.advertise<std_msgs::UInt32>("omninav/stereo_dropped", 1, true);
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("omninav/map", 1, true);
    stereo_map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("omninav/map_stereo", 1, true);
    lrf_map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("omninav/map_lrf", 1, true);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("omninav/obstacles", 1, true);
    // Wall timers: a stale sensor is stale in wall time, even when /clock stops too.
    watchdog_ = nh_.createWallTimer(ros::WallDuration(0.01), &NavigationNode::OnWatchdog, this);
    maps_ = nh_.createWallTimer(ros::WallDuration(1.0 / ros_.node.map_publish_rate_hz),
                                &NavigationNode::OnMaps, this);
    PublishStatus(Status::kIdle);
  }

 private:
  void OnOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    OdomRecord r;
    std::string why;
    if (!io::DecodeOdometry(*msg, &r, &why)) return Warn("odometry: " + why);
    r.time_s = msg->header.stamp.toSec();
    navigator_->AddOdometry(r);
    odom_ = r;
  }

  // The stereo intake (its own thread, never behind a scan's work): keeps the newest frame
  // for the main thread. A frame older than the newest scan by more than stereo_max_age_s,
  // or replaced by a newer one before it was mapped, is dropped and counted.
  void OnDisparity(const stereo_msgs::DisparityImage::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(stereo_mu_);
    const double newest = newest_scan_s_.load();
    if (newest > 0.0 && newest - msg->header.stamp.toSec() > ros_.node.stereo_max_age_s) {
      ++dropped_;
      return;
    }
    if (pending_stereo_) ++dropped_;
    pending_stereo_ = msg;
  }

  // Maps the newest frame the intake kept (main thread, after a scan's command is out).
  void MapPendingStereo() {
    stereo_msgs::DisparityImage::ConstPtr msg;
    {
      std::lock_guard<std::mutex> lock(stereo_mu_);
      msg.swap(pending_stereo_);
    }
    if (msg) {
      StereoRecord frame;
      frame.time_s = msg->header.stamp.toSec();
      std::string why;
      if (!io::DecodeDisparity(*msg, sensors_.stereo, &frame.disparity, &why)) {
        Warn("disparity: " + why);
      } else {
        navigator_->AddStereo(frame);
      }
    }
    if (dropped_ != published_dropped_) PublishDropped();
  }

  void OnGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    const std::string frame = io::FrameName(msg->header.frame_id);
    if (!frame.empty() && frame != ros_.map_frame) {
      return Warn("goal in frame '" + frame + "', not the map frame '" + ros_.map_frame + "'");
    }
    goal_ = Eigen::Vector2d(msg->pose.position.x, msg->pose.position.y);
    navigator_->SetGoal(*goal_);
    PublishStatus(Status::kDriving);
  }

  void OnScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    LaserRecord scan;
    std::string why;
    if (!io::DecodeScan(*msg, sensors_.lrf, &scan, &why)) return Warn("scan: " + why);
    scan.time_s = msg->header.stamp.toSec();
    newest_scan_s_ = scan.time_s;
    // The newest stereo frame goes into the map after this scan's command is out.
    struct MapStereoAfter {
      NavigationNode* node;
      ~MapStereoAfter() { node->MapPendingStereo(); }
    } map_stereo_after{this};
    last_scan_wall_ = ros::WallTime::now();
    const nav::CycleResult c = navigator_->AddScan(scan);
    PublishPose(c.world_T_robot, msg->header.stamp);
    PublishMovers(scan.time_s, msg->header.stamp);
    if (!goal_) return;
    if ((c.world_T_robot.translation() - *goal_).norm() <= goal_tolerance_m_) {
      return Finish(Status::kReached);
    }
    if (c.unreachable) return Finish(Status::kUnreachable);
    if (status_ != Status::kDriving) PublishStatus(Status::kDriving);
    geometry_msgs::Twist twist;
    twist.linear.x = c.command.v_mps;
    twist.angular.z = c.command.omega_radps;
    cmd_pub_.publish(twist);
    PublishPath(c.path, msg->header.stamp);
  }

  void OnWatchdog(const ros::WallTimerEvent&) {
    // (A goal before the first scan waits for it.)
    if (!goal_ || status_ == Status::kSensorsStale || last_scan_wall_.isZero()) return;
    if ((ros::WallTime::now() - last_scan_wall_).toSec() <= ros_.node.scan_timeout_s) return;
    Stop();
    PublishStatus(Status::kSensorsStale);
  }

  void OnMaps(const ros::WallTimerEvent&) {
    const mapping::MapBuilder& map = navigator_->map();
    const mapping::CellBox block = map.ExploredBounds();
    if (block.width() <= 0 || block.height() <= 0) return;
    const double res = map.options().grid.resolution_m;
    const ros::Time now = ros::Time::now();
    map_pub_.publish(Grid(block, res, ros_.map_frame, now, [&](const mapping::CellIndex& c) {
      return map.Observed(c) ? (map.Free(c) ? int8_t{0} : int8_t{100}) : int8_t{-1};
    }));
    lrf_map_pub_.publish(Grid(block, res, ros_.map_frame, now, [&](const mapping::CellIndex& c) {
      return Percent(map.LrfProbability(c), map.layers(c).lrf.touched);
    }));
    if (sensors_.has_stereo) {
      stereo_map_pub_.publish(
          Grid(block, res, ros_.map_frame, now, [&](const mapping::CellIndex& c) {
            return Percent(map.StereoProbability(c), map.layers(c).stereo.touched);
          }));
    }
    pcl::PointCloud<pcl::PointXYZ> cloud;
    const mapping::HeightOcTree& tree = map.octree();
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      if (tree.isNodeOccupied(*it)) cloud.push_back(pcl::PointXYZ(it.getX(), it.getY(), it.getZ()));
    }
    sensor_msgs::PointCloud2 msg;
    pcl::toROSMsg(cloud, msg);
    msg.header.frame_id = ros_.map_frame;
    msg.header.stamp = now;
    cloud_pub_.publish(msg);
  }

  void Finish(Status s) {
    Stop();
    goal_.reset();
    PublishStatus(s);
  }
  void Stop() { cmd_pub_.publish(geometry_msgs::Twist()); }

  void PublishStatus(Status s) {
    status_ = s;
    std_msgs::String m;
    m.data = StatusName(s);
    status_pub_.publish(m);
  }
  // The movers tracked at the scan (mapping::MoverTracker, confirmed ones): each at its
  // position, facing the way it walks.
  void PublishMovers(double t, const ros::Time& stamp) {
    geometry_msgs::PoseArray a;
    a.header.frame_id = ros_.map_frame;
    a.header.stamp = stamp;
    for (const mapping::Mover& m : navigator_->map().movers().tracks()) {
      if (!m.confirmed) continue;
      const Eigen::Vector2d p = m.At(t);
      a.poses.push_back(
          io::EncodePose(Pose2(p.x(), p.y(), std::atan2(m.velocity.y(), m.velocity.x()))));
    }
    movers_pub_.publish(a);
  }
  void PublishDropped() {
    published_dropped_ = dropped_;
    std_msgs::UInt32 m;
    m.data = static_cast<uint32_t>(published_dropped_);
    dropped_pub_.publish(m);
  }
  void PublishPath(const std::vector<Eigen::Vector2d>& path, const ros::Time& stamp) {
    nav_msgs::Path p;
    p.header.frame_id = ros_.map_frame;
    p.header.stamp = stamp;
    for (const Eigen::Vector2d& q : path) {
      geometry_msgs::PoseStamped s;
      s.header = p.header;
      s.pose = io::EncodePose(Pose2(q.x(), q.y(), 0.0));
      p.poses.push_back(s);
    }
    path_pub_.publish(p);
  }
  // The estimate as nav_msgs/Odometry and as map -> odom on /tf (with the latest odometry).
  void PublishPose(const Pose2& world_T_robot, const ros::Time& stamp) {
    nav_msgs::Odometry o;
    o.header.frame_id = ros_.map_frame;
    o.header.stamp = stamp;
    o.child_frame_id = ros_.base_frame;
    o.pose.pose = io::EncodePose(world_T_robot);
    pose_pub_.publish(o);
    const Pose2 odom_T_robot = odom_ ? odom_->odom_T_robot : Pose2();
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(io::EncodeTransformStamped(world_T_robot * odom_T_robot.inverse(), 0.0,
                                                       stamp.toSec(), ros_.map_frame,
                                                       ros_.odom_frame));
    tf_pub_.publish(tf);
  }
  void Warn(const std::string& what) { ROS_WARN_THROTTLE(5.0, "omninav_node: %s", what.c_str()); }

  ros::NodeHandle nh_;
  RosOptions ros_;
  SensorConfig sensors_;
  std::unique_ptr<nav::Navigator> navigator_;
  double goal_tolerance_m_ = 0.3;
  ros::Subscriber scan_sub_, stereo_sub_, odom_sub_, goal_sub_;
  ros::Publisher cmd_pub_, path_pub_, pose_pub_, tf_pub_, status_pub_, dropped_pub_, movers_pub_;
  ros::Publisher map_pub_, stereo_map_pub_, lrf_map_pub_, cloud_pub_;
  ros::WallTimer watchdog_, maps_;
  std::optional<Eigen::Vector2d> goal_;
  std::optional<OdomRecord> odom_;
  std::atomic<double> newest_scan_s_{0.0};  // the newest scan's stamp (0: none yet)
  ros::CallbackQueue stereo_queue_;
  std::mutex stereo_mu_;
  stereo_msgs::DisparityImage::ConstPtr pending_stereo_;  // kept by the intake, not mapped yet
  ros::WallTime last_scan_wall_;
  Status status_ = Status::kIdle;
  std::atomic<long> dropped_{0};
  long published_dropped_ = -1;
  // Last: stopped first, before what its thread uses goes.
  ros::AsyncSpinner stereo_spinner_{1, &stereo_queue_};
};

}  // namespace

int RunNavigationNode(int argc, char** argv) {
  ros::init(argc, argv, "omninav_node");
  ros::NodeHandle nh, pnh("~");
  return RunGuarded("omninav_node", [&] {
    const NodeFiles files = LoadNodeFiles(pnh);
    NavigationNode node(nh, files.config, files.sensors);
    ros::spin();
  });
}

}  // namespace omninav::rosnode
