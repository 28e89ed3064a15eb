#include "omninav/rosnode/ros_master.h"

#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

namespace omninav::rosnode {
namespace {

int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
    socklen_t len = sizeof(addr);
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) port = ntohs(addr.sin_port);
  }
  close(fd);
  return port;
}

}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv) {
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ == 0) {
    setpgid(0, 0);
    // A parent that dies without its destructor (a crash, an abort under a sanitizer) takes
    // the child with it: SIGTERM, which roslaunch passes on to the processes it started.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    std::vector<char*> args;
    for (std::string& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
}

bool ChildProcess::Running() {
  if (pid_ <= 0) return false;
  if (waitpid(pid_, nullptr, WNOHANG) != pid_) return true;
  pid_ = -1;
  return false;
}

ChildProcess::~ChildProcess() {
  if (pid_ <= 0) return;
  kill(-pid_, SIGINT);
  for (int i = 0; i < 50; ++i) {
    if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
    usleep(100000);
  }
  kill(-pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
}

RosMaster::RosMaster(const std::string& ros_home) {
  const std::string port = std::to_string(FreePort());
  uri_ = "http://127.0.0.1:" + port;
  setenv("ROS_MASTER_URI", uri_.c_str(), 1);
  setenv("ROS_HOME", ros_home.c_str(), 1);
  setenv("ROS_LOG_DIR", ros_home.c_str(), 1);
  setenv("ROS_IP", "127.0.0.1", 1);
  core_ = std::make_unique<ChildProcess>(std::vector<std::string>{"roscore", "-p", port});
}

}  // namespace omninav::rosnode
