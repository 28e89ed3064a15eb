// Interrupting `build` and `navigate --record` (SIGINT, SIGTERM) at moments drawn at random
// leaves every output whole or absent, never torn, and no staging directory behind.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>
#include <vector>

#include "helpers/test_helpers.h"
#include "omninav/io/record_source.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;
using omninav::testing::ReadText;
using omninav::testing::SourcePath;
using omninav::testing::TempDir;

// Runs the tool with `args`, sends `sig` after `delay_s` (unless it has ended), returns the
// exit status, or minus the signal that killed it.
int RunAndSignal(const std::vector<std::string>& args, int sig, double delay_s) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(OMNINAV_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(OMNINAV_BINARY, argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

size_t Entries(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), {}));
}

TEST(InterruptTest, BuildOutputsAreWholeOrAbsentAtAnyMoment) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> delay(0.0, 1.5);  // the sample builds in about 1 s
  int partial = 0, complete = 0, absent = 0;
  for (int run = 0; run < 8; ++run) {
    TempDir dir;
    const std::string out = dir / "maps";
    const int sig = run % 2 ? SIGTERM : SIGINT;
    const double d = delay(rng);
    const int code = RunAndSignal({"build", SourcePath("data/sample"), "-q", "-o", out}, sig, d);
    SCOPED_TRACE("run " + std::to_string(run) + ", signal after " + std::to_string(d) + " s");
    // Killed by the signal itself: it came while the dynamic loader was still starting the
    // program (on a loaded machine a few hundred libraries take that long), before main()
    // set its handlers - nothing can have been written then.
    ASSERT_TRUE(code == 0 || code == 130 || code == -sig) << code;
    // Nothing but OUT (or nothing) in its parent: no staging directory, no temporary file.
    EXPECT_LE(Entries(dir.path()), 1u);
    if (code == -sig) {
      EXPECT_EQ(Entries(dir.path()), 0u);
      ++absent;
      continue;
    }
    if (!fs::exists(out)) {
      EXPECT_EQ(code, 130);
      ++absent;
      continue;
    }
    for (const char* f :
         {"map.bt", "obstacles.pcd", "freespace.pgm", "freespace.yaml", "lrf.pgm", "stereo.pgm",
          "height_mean.png", "panel.png", "trajectory.png", "trajectory.tum", "report.json"}) {
      EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    }
    const auto report = nlohmann::json::parse(ReadText(out + "/report.json"));
    EXPECT_EQ(report["partial"].get<bool>(), code == 130);
    (code == 130 ? partial : complete) += 1;
  }
  // The draw of moments covers more than one case (fixed seed: the same every run).
  EXPECT_GT(partial + absent, 0);
}

TEST(InterruptTest, ARecordedNavigationRunIsWholeOrAbsent) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> delay(0.1, 2.5);
  for (int run = 0; run < 4; ++run) {
    TempDir dir;
    const std::string rec = dir / "run";
    const double d = delay(rng);
    const int code =
        RunAndSignal({"navigate", "--world", SourcePath("data/worlds/low_before_tall.yaml"), "-q",
                      "--record", rec},
                     run % 2 ? SIGTERM : SIGINT, d);
    SCOPED_TRACE("run " + std::to_string(run) + ", signal after " + std::to_string(d) + " s");
    const int sig = run % 2 ? SIGTERM : SIGINT;
    ASSERT_TRUE(code == 0 || code == 130 || code == -sig) << code;  // -sig: see above
    EXPECT_LE(Entries(dir.path()), 1u);
    if (code != 0) {
      EXPECT_FALSE(fs::exists(rec));  // an interrupted run is not recorded half
    } else {
      auto source = io::OpenLog(rec);  // a finished one reads through
      long n = 0;
      while (source->Next()) ++n;
      EXPECT_GT(n, 100);
    }
  }
}

}  // namespace
}  // namespace omninav
