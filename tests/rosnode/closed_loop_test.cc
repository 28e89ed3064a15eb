// The closed loop over real ROS transport: a roscore started on a free port for this test
// binary, omninav_sim_node (the time source, /clock) and omninav_node as processes, goals
// and observations through topics; outcomes judged on the simulator's truth.

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>

#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt32.h>
#include <stereo_msgs/DisparityImage.h>
#include <tf2_msgs/TFMessage.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "helpers/test_helpers.h"
#include "omninav/io/convert.h"
#include "omninav/rosnode/ros_master.h"
#include "omninav/sim/world_io.h"

namespace {

using omninav::testing::SourcePath;
using omninav::testing::TempDir;
using Child = omninav::rosnode::ChildProcess;

// Simulated seconds per wall second (omninav_sim_node's ~rate). Under the sanitizers every
// process here is 2-4x slower, the simulator's sensors included: at the wall clock's pace the
// node falls behind its sensors (CI: the lab run's estimate lagged the truth by up to 0.4 m,
// the robot touched a wall and gave up). At half pace it keeps up as the Release build does.
// Waits for something simulated (a goal reached) are in simulated seconds, divided by the
// rate; the watchdog's are in wall time, as the node's are.
constexpr double kSimRate = OMNINAV_SIM_RATE;
double SimSeconds(double s) { return s / kSimRate; }

// roscore for the whole binary, on a free port, with its logs in a temporary directory.
class RosCore : public ::testing::Environment {
 public:
  void SetUp() override {
    core_ = std::make_unique<omninav::rosnode::RosMaster>(home_.path());
    int argc = 1;
    char name[] = "closed_loop_test";
    char* argv[] = {name, nullptr};
    ros::init(argc, argv, "closed_loop_test", ros::init_options::NoSigintHandler);
    for (int i = 0; i < 300 && !ros::master::check(); ++i) usleep(100000);
    ASSERT_TRUE(ros::master::check()) << "roscore did not come up on " << core_->uri();
    ros::param::set("/use_sim_time", true);
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
  }
  void TearDown() override {
    spinner_.reset();
    ros::shutdown();
    core_.reset();
  }

 private:
  TempDir home_;
  std::unique_ptr<omninav::rosnode::RosMaster> core_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

// One closed loop: the simulator in `world` and the navigation node, and what the test sees.
class ClosedLoop {
 public:
  explicit ClosedLoop(const std::string& world) : n_(++runs_) {
    const std::string suffix = std::to_string(n_);
    sim_ = std::make_unique<Child>(std::vector<std::string>{
        OMNINAV_SIM_NODE, "_world:=" + SourcePath("data/worlds/" + world + ".yaml"),
        "_rate:=" + std::to_string(kSimRate), "__name:=sim" + suffix});
    node_ =
        std::make_unique<Child>(std::vector<std::string>{OMNINAV_NODE, "__name:=omninav" + suffix});
    status_sub_ = nh_.subscribe<std_msgs::String>("omninav/status", 10,
                                                  [this](const std_msgs::String::ConstPtr& m) {
                                                    std::lock_guard<std::mutex> lock(mu_);
                                                    status_ = m->data;
                                                  });
    dropped_sub_ = nh_.subscribe<std_msgs::UInt32>(
        "omninav/stereo_dropped", 10,
        [this](const std_msgs::UInt32::ConstPtr& m) { dropped_ = m->data; });
    clearance_sub_ = nh_.subscribe<std_msgs::Float64>(
        "omninav_sim/clearance", 100, [this](const std_msgs::Float64::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mu_);
          min_clearance_ = std::min(min_clearance_, m->data);
        });
    tf_sub_ = nh_.subscribe<tf2_msgs::TFMessage>("/tf", 100,
                                                 [this](const tf2_msgs::TFMessage::ConstPtr& m) {
                                                   for (const auto& t : m->transforms) {
                                                     if (t.child_frame_id != "base_link_truth")
                                                       continue;
                                                     std::lock_guard<std::mutex> lock(mu_);
                                                     truth_x_ = t.transform.translation.x;
                                                     truth_y_ = t.transform.translation.y;
                                                   }
                                                 });
    estimate_sub_ = nh_.subscribe<nav_msgs::Odometry>(
        "omninav/odometry", 100, [this](const nav_msgs::Odometry::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mu_);
          trace_.push_back({m->header.stamp.toSec(), m->pose.pose.position.x,
                            m->pose.pose.position.y, truth_x_, truth_y_,
                            ros::WallTime::now().toSec()});
        });
    map_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
        "omninav/map", 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mu_);
          map_ = m;
        });
    cmd_sub_ = nh_.subscribe<geometry_msgs::Twist>(
        "/cmd_vel", 100, [this](const geometry_msgs::Twist::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mu_);
          cmds_.push_back({ros::WallTime::now().toSec(), m->linear.x, m->angular.z});
        });
    goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
    pause_pub_ = nh_.advertise<std_msgs::Bool>("omninav_sim/pause_scan", 1, true);
  }

  // The subscribers go first: shutting one down waits for its callback running on the
  // spinner's threads, which would otherwise write into members already destroyed.
  ~ClosedLoop() {
    for (ros::Subscriber* s : {&status_sub_, &dropped_sub_, &clearance_sub_, &tf_sub_, &cmd_sub_,
                               &estimate_sub_, &map_sub_}) {
      s->shutdown();
    }
  }
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  // Sends the goal until the node says it is driving (false after `timeout_s`).
  bool Go(double x, double y, double timeout_s = 60.0) {
    geometry_msgs::PoseStamped goal;
    goal.header.frame_id = "map";
    goal.pose.position.x = x;
    goal.pose.position.y = y;
    goal.pose.orientation.w = 1.0;
    return WaitFor([&] { return status() == "driving"; }, timeout_s,
                   [&] { goal_pub_.publish(goal); });
  }
  // Waits (wall time) until `done`, calling `each` every 0.1 s.
  static bool WaitFor(
      const std::function<bool()>& done, double timeout_s,
      const std::function<void()>& each = [] {}) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::WallTime::now() < end) {
      each();
      if (done()) return true;
      ros::WallDuration(0.1).sleep();
    }
    return done();
  }
  std::string status() {
    std::lock_guard<std::mutex> lock(mu_);
    return status_;
  }
  double min_clearance() {
    std::lock_guard<std::mutex> lock(mu_);
    return min_clearance_;
  }
  double TruthDistanceTo(double x, double y) {
    std::lock_guard<std::mutex> lock(mu_);
    return std::hypot(truth_x_ - x, truth_y_ - y);
  }
  struct Cmd {
    double wall_s, v, omega;
  };
  std::vector<Cmd> cmds() {
    std::lock_guard<std::mutex> lock(mu_);
    return cmds_;
  }
  void PauseScans(bool pause) {
    std_msgs::Bool m;
    m.data = pause;
    pause_pub_.publish(m);
  }
  unsigned dropped() const { return dropped_; }
  // Each estimate the node published (map frame) beside the truth last seen (world frame)
  // and the wall time: what a failed run prints to explain itself.
  struct TracePoint {
    double stamp_s, x, y, truth_x, truth_y, wall_s;
  };
  // The node's last free-space map as a PGM (map_server's values) at `path`, with its origin.
  std::string SaveMap(const std::string& path) {
    std::lock_guard<std::mutex> lock(mu_);
    if (!map_) return "no map received";
    const auto& info = map_->info;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return "cannot write " + path;
    std::fprintf(f, "P5\n%u %u\n255\n", info.width, info.height);
    for (int y = static_cast<int>(info.height) - 1; y >= 0; --y) {
      for (unsigned x = 0; x < info.width; ++x) {
        const int8_t v = map_->data[y * info.width + x];
        std::fputc(v < 0 ? 205 : (v == 0 ? 254 : 0), f);
      }
    }
    std::fclose(f);
    char line[200];
    std::snprintf(line, sizeof line, "%s: %ux%u cells of %.3f m, origin (%.2f, %.2f) (map frame)",
                  path.c_str(), info.width, info.height, info.resolution, info.origin.position.x,
                  info.origin.position.y);
    return line;
  }
  std::string Trace(double every_s = 2.0) {
    std::lock_guard<std::mutex> lock(mu_);
    std::string out;
    double next = -1e9;
    char line[160];
    for (const TracePoint& p : trace_) {
      if (p.stamp_s < next) continue;
      next = p.stamp_s + every_s;
      std::snprintf(line, sizeof line,
                    "  t %7.2f s (wall %6.2f): estimate (%6.2f, %6.2f), truth (%6.2f, %6.2f)\n",
                    p.stamp_s - trace_.front().stamp_s, p.wall_s - trace_.front().wall_s, p.x, p.y,
                    p.truth_x, p.truth_y);
      out += line;
    }
    return out;
  }
  ros::NodeHandle& nh() { return nh_; }

 private:
  static inline int runs_ = 0;
  int n_;
  ros::NodeHandle nh_;
  std::unique_ptr<Child> sim_, node_;
  ros::Subscriber status_sub_, dropped_sub_, clearance_sub_, tf_sub_, cmd_sub_, estimate_sub_,
      map_sub_;
  nav_msgs::OccupancyGrid::ConstPtr map_;
  ros::Publisher goal_pub_, pause_pub_;
  std::mutex mu_;
  std::string status_;
  double min_clearance_ = 1e9, truth_x_ = 0.0, truth_y_ = 0.0;
  std::vector<TracePoint> trace_;
  std::vector<Cmd> cmds_;
  std::atomic<unsigned> dropped_{0};
};

// The goal (world frame; default: the world's), sent in the node's map frame (where the robot
// started).
void ExpectReaches(const std::string& world, std::optional<Eigen::Vector2d> goal = std::nullopt) {
  const omninav::sim::World w =
      omninav::sim::LoadWorld(SourcePath("data/worlds/" + world + ".yaml"));
  if (!goal) goal = w.goal;
  ASSERT_TRUE(goal.has_value());
  const double x = goal->x(), y = goal->y();
  const Eigen::Vector2d in_map = w.start.inverse() * *goal;
  ClosedLoop loop(world);
  ASSERT_TRUE(loop.Go(in_map.x(), in_map.y())) << "status " << loop.status();
  ASSERT_TRUE(ClosedLoop::WaitFor(
      [&] { return loop.status() == "reached" || loop.status() == "unreachable"; },
      SimSeconds(180.0)))
      << "status " << loop.status();
  EXPECT_EQ(loop.status(), "reached")
      << "the run (estimate in the map frame):\n"
      << loop.Trace() << "the last map: " << loop.SaveMap("closed_loop_" + world + "_map.pgm");
  // Judged on the truth: within the goal tolerance (0.3 m) and the estimate's error of it.
  EXPECT_LT(loop.TruthDistanceTo(x, y), 0.45);
  EXPECT_GT(loop.min_clearance(), 0.0) << "the robot touched an obstacle";
  std::printf("%s: reached %.2f m from the goal (truth), minimum clearance %.3f m\n", world.c_str(),
              loop.TruthDistanceTo(x, y), loop.min_clearance());
}

TEST(ClosedLoopTest, TheRobotReachesTheLabsGoal) { ExpectReaches("lab"); }

// Past the low box, 0.85 m before the tall wall. Not the world's goal (4.5, 2.8): that lies
// 0.65 m from the opening beside the tall wall, where the LRF gets no return, so the cells round
// it are free only once the stereo has shown them from afar, and the closest admissible stop is
// 0.29-0.30 m from it against a 0.3 m tolerance. Reaching it depends on how many stereo frames
// the node maps: offline 37 s at 10 Hz, a 54 s detour at 3 Hz; live with both cores loaded,
// unreachable once in six (issue 17's route field is the planner's side of that).
TEST(ClosedLoopTest, TheRobotPassesTheLowBoxWithoutTouchingIt) {
  ExpectReaches("low_before_tall", Eigen::Vector2d(4.6, 1.5));
}

// Issue 17: the node tracks the people walking the corridor and publishes them
// (omninav/movers, map frame), each on a walker's path (the map frame is the world's here: the
// robot starts at the origin).
TEST(ClosedLoopTest, TheNodePublishesThePeopleItTracks) {
  const omninav::sim::World w =
      omninav::sim::LoadWorld(SourcePath("data/worlds/corridor_walkers.yaml"));
  ASSERT_EQ(w.start.translation().norm(), 0.0);
  std::mutex mu;
  std::vector<Eigen::Vector2d> seen;
  ClosedLoop loop("corridor_walkers");
  ros::Subscriber movers = loop.nh().subscribe<geometry_msgs::PoseArray>(
      "omninav/movers", 10, [&](const geometry_msgs::PoseArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mu);
        for (const auto& p : m->poses) seen.emplace_back(p.position.x, p.position.y);
      });
  ASSERT_TRUE(loop.Go(w.goal->x(), w.goal->y())) << "status " << loop.status();
  const auto count = [&] {
    std::lock_guard<std::mutex> lock(mu);
    return seen.size();
  };
  EXPECT_TRUE(ClosedLoop::WaitFor([&] { return count() >= 10; }, SimSeconds(60.0)))
      << count() << " mover poses; status " << loop.status();
  movers.shutdown();
  // Each within a metre of some walker's path.
  const auto to_path = [&](const Eigen::Vector2d& p) {
    double best = 1e9;
    for (const auto& walker : w.walkers) {
      for (size_t i = 1; i < walker.path.size(); ++i) {
        const Eigen::Vector2d a = walker.path[i - 1], d = walker.path[i] - a;
        const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + u * d - p).norm());
      }
    }
    return best;
  };
  double worst = 0.0;
  for (const Eigen::Vector2d& p : seen) worst = std::max(worst, to_path(p));
  EXPECT_LT(worst, 1.0);
  std::printf("%zu mover poses published, at most %.2f m off a walker's path\n", seen.size(),
              worst);
}

// Scans stop: the node's watchdog zeroes the twist within 0.6 s of the last scan and says why;
// stale stereo frames flooding in are dropped and counted, and the node keeps pace with the scans.
TEST(ClosedLoopTest, StaleSensorsStopTheRobotAndStaleFramesAreDropped) {
  ClosedLoop loop("lab");
  ASSERT_TRUE(loop.Go(17.5, 0.0)) << "status " << loop.status();
  ASSERT_TRUE(ClosedLoop::WaitFor(
      [&] {
        const auto c = loop.cmds();
        return c.size() > 20 && std::fabs(c.back().v) > 0.05;
      },
      60.0));
  // A flood of frames stamped long ago (the simulated clock started at 1 s).
  ros::Publisher flood = loop.nh().advertise<stereo_msgs::DisparityImage>("/stereo/disparity", 100);
  ASSERT_TRUE(ClosedLoop::WaitFor([&] { return flood.getNumSubscribers() > 0; }, 10.0));
  ros::WallDuration(0.5).sleep();  // the connection's header exchange
  stereo_msgs::DisparityImage old;
  old.header.stamp = ros::Time(1.0);
  old.image.encoding = "32FC1";
  const size_t before = loop.cmds().size();
  for (int i = 0; i < 200; ++i) flood.publish(old);
  ASSERT_TRUE(ClosedLoop::WaitFor([&] { return loop.dropped() >= 50; }, 10.0))
      << "dropped " << loop.dropped();
  // Still answering scans (the flood may hold a slow build's node up for a moment).
  EXPECT_TRUE(ClosedLoop::WaitFor([&] { return loop.cmds().size() > before; }, 5.0))
      << loop.cmds().size() << " commands, " << before << " before the flood";
  loop.PauseScans(true);
  ASSERT_TRUE(ClosedLoop::WaitFor([&] { return loop.status() == "sensors stale"; }, 5.0));
  // The watchdog's zero twist is the last command; the one before it answered the last scan
  // the node received. Both reach this test the same way, so the pause message's and the
  // commands' delivery delays cancel: what is left is the timeout (0.5 s) and the watchdog's
  // own delay.
  ASSERT_TRUE(ClosedLoop::WaitFor(
      [&] {
        const auto c = loop.cmds();
        return c.back().v == 0.0 && c.back().omega == 0.0;
      },
      5.0));
  const auto cmds = loop.cmds();
  ASSERT_GT(cmds.size(), before + 1);
  const double last_scan_answered = cmds[cmds.size() - 2].wall_s;
  const double stopped_after = cmds.back().wall_s - last_scan_answered;
  std::printf(
      "scans paused: zero twist %.3f s after the last scan's command; %u stale frames "
      "dropped\n",
      stopped_after, loop.dropped());
  EXPECT_GE(stopped_after, 0.4);  // not before the timeout, less the scan's processing
  EXPECT_LE(stopped_after, 0.6);
  loop.PauseScans(false);
  EXPECT_TRUE(ClosedLoop::WaitFor([&] { return loop.status() == "driving"; }, 5.0));
}

// rviz with launch/omninav.rviz on an Xvfb display (Mesa's software renderer) while the
// robot drives: a screenshot shows the fused map's free space, the path and the robot. Five
// shots 4 s apart from 12 s on: on a loaded machine rviz may not have drawn the newest path in
// one of them (the path is replaced at each scan), so one shot showing all three is enough.
struct RvizPixels {
  long free = 0, path = 0, robot = 0;
  bool AllShown() const { return free > 5000 && path > 10 && robot > 10; }
};

RvizPixels CountRvizPixels(const cv::Mat& image) {
  RvizPixels n;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 360; c < image.cols; ++c) {          // right of the displays panel
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);  // BGR
      if (p[0] > 200 && p[1] > 200 && p[2] > 200 && std::abs(p[0] - p[2]) < 8) ++n.free;
      auto near = [&](int r, int g, int b) {
        return std::abs(p[2] - r) <= 12 && std::abs(p[1] - g) <= 12 && std::abs(p[0] - b) <= 12;
      };
      n.path += near(25, 255, 0);   // the Path display's colour (launch/omninav.rviz)
      n.robot += near(255, 25, 0);  // the Odometry display's arrow
    }
  }
  return n;
}

TEST(ClosedLoopTest, RvizShowsTheMapsThePathAndTheRobotUnderXvfb) {
  ClosedLoop loop("lab");
  ASSERT_TRUE(loop.Go(17.5, 0.0)) << "status " << loop.status();
  TempDir dir;
  constexpr int kShots = 5;
  const std::string cmd = "xvfb-run -a -s '-screen 0 1280x900x24' sh -c 'rviz -d " +
                          SourcePath("launch/omninav.rviz") + " >" + (dir / "rviz.log") +
                          " 2>&1 & pid=$!; sleep 8; for i in $(seq " + std::to_string(kShots) +
                          "); do sleep 4; import -window root " + (dir / "rviz_$i.png") +
                          "; done; kill $pid; wait $pid' >/dev/null 2>&1";
  ASSERT_NE(std::system(cmd.c_str()), -1);
  bool any_image = false, shown = false;
  for (int i = 1; i <= kShots && !shown; ++i) {
    const cv::Mat image = cv::imread(dir / ("rviz_" + std::to_string(i) + ".png"));
    if (image.empty()) continue;
    any_image = true;
    const RvizPixels n = CountRvizPixels(image);
    std::printf("rviz screenshot %d: %ld free-space, %ld path, %ld robot pixels\n", i, n.free,
                n.path, n.robot);
    shown = n.AllShown();  // the lab's room: about 30 000 free-space pixels at this zoom
  }
  ASSERT_TRUE(any_image) << "no screenshot; rviz said: "
                         << omninav::testing::ReadText(dir / "rviz.log");
  EXPECT_TRUE(shown) << "no screenshot showed the free space, the path and the robot";
}

// launch/replay.launch as a user runs it: `roslaunch` finds the package (a directory on
// ROS_PACKAGE_PATH holding this checkout's package.xml, launch files, configuration and
// this build's node), plays the bundled sample converted to a bag on its clock through
// omninav_node, and ends with the bag; the node publishes the fused map meanwhile.
TEST(ClosedLoopTest, TheReplayLaunchFilePlaysABagThroughTheNode) {
  namespace fs = std::filesystem;
  TempDir dir;
  const std::string bag = dir / "sample.bag";
  omninav::io::ConvertLog(SourcePath("data/sample"), {}, bag, false);
  const fs::path package = dir / "omninav";
  fs::create_directories(package / "apps");
  for (const char* entry : {"package.xml", "launch", "data"}) {
    fs::create_symlink(SourcePath(entry), package / entry);
  }
  fs::create_symlink(OMNINAV_NODE, package / "apps" / "omninav_node");
  setenv("ROS_PACKAGE_PATH", (package.string() + ":/usr/share").c_str(), 1);
  ros::NodeHandle nh;
  std::mutex mu;
  long free_cells = 0, messages = 0;
  ros::Subscriber map_sub = nh.subscribe<nav_msgs::OccupancyGrid>(
      "omninav/map", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mu);
        ++messages;
        free_cells = std::count(m->data.begin(), m->data.end(), 0);
      });
  Child launch({"roslaunch", (package / "launch" / "replay.launch").string(), "bag:=" + bag,
                "sensors:=" + (dir / "sensors.yaml"), "rate:=2"});
  const bool ended = ClosedLoop::WaitFor([&] { return !launch.Running(); }, 120.0);
  std::printf("replay: %ld maps, the last with %ld free cells\n", messages, free_cells);
  EXPECT_TRUE(ended) << "roslaunch did not end with the bag";
  std::lock_guard<std::mutex> lock(mu);
  EXPECT_GE(messages, 5);        // 1 Hz over the 26 s the 51.7 s bag takes at rate 2
  EXPECT_GT(free_cells, 20000);  // `build data/sample --pose egomotion`: 23 327 (the node: 23 247)
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new RosCore);
  return RUN_ALL_TESTS();
}
