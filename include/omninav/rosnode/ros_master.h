#pragma once

#include <memory>
#include <string>
#include <vector>

#include <sys/types.h>

namespace omninav::rosnode {

// A child process in its own process group, stopped (SIGINT, then SIGKILL after 5 s) when
// destroyed. argv[0] is looked up on PATH.
class ChildProcess {
 public:
  explicit ChildProcess(std::vector<std::string> argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // False once the process has ended (reaped here).
  bool Running();

 private:
  pid_t pid_ = -1;
};

// A roscore of its own, for tests and benches: on a free port of 127.0.0.1, its logs under
// `ros_home`; sets ROS_MASTER_URI, ROS_HOME, ROS_LOG_DIR and ROS_IP for this process and its
// children (so call it before ros::init). Stopped when destroyed.
class RosMaster {
 public:
  explicit RosMaster(const std::string& ros_home);
  const std::string& uri() const { return uri_; }

 private:
  std::string uri_;
  std::unique_ptr<ChildProcess> core_;
};

}  // namespace omninav::rosnode
