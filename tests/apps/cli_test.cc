// The command-line tool end to end: exit codes and messages as documented in the README.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>

#include "helpers/test_helpers.h"
#include "omninav/io/sensor_config_io.h"

namespace fs = std::filesystem;

namespace omninav {
namespace {

using omninav::testing::RunCommand;
using omninav::testing::SourcePath;
using omninav::testing::TempDir;
using omninav::testing::WriteText;

std::string Bin() { return OMNINAV_BINARY; }

// A world with a short path, so that a simulation takes well under a second.
std::string ShortWorld(const TempDir& dir) {
  WriteText(dir / "w.yaml",
            "name: short\nobjects:\n"
            "  - {type: box, center: [3.0, 0.0], size: [0.1, 4.0], z: [0.0, 2.0]}\n"
            "robot:\n  start: [0.0, 0.0, 0.0]\n  goal: [2.0, 0.0]\n  path: [[1.0, 0.0]]\n");
  return dir / "w.yaml";
}

TEST(CliTest, SimulateThenInfo) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(
      RunCommand(Bin() + " simulate " + ShortWorld(dir) + " -o " + (dir / "log") + " -q", &out), 0)
      << out;
  EXPECT_NE(out.find("LASER"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "log/truth/preview.png"));
  ASSERT_EQ(RunCommand(Bin() + " info " + (dir / "log"), &out), 0) << out;
  EXPECT_NE(out.find("LASER"), std::string::npos);
  EXPECT_NE(out.find("10.00 Hz"), std::string::npos) << out;
  EXPECT_NE(out.find("truth:     yes"), std::string::npos) << out;
}

TEST(CliTest, ABrokenClockIsReportedNotRefused) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(
      RunCommand(Bin() + " simulate " + ShortWorld(dir) + " -o " + (dir / "log") + " -q", &out), 0)
      << out;
  // One ODOM 6 ms before the record written before it, and one denormal LASER stamp.
  std::string tsv = omninav::testing::ReadText(dir / "log/log.tsv");
  const auto restamp = [&tsv](const std::string& from, const std::string& to) {
    const size_t at = tsv.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    tsv.replace(at, from.size(), to);
  };
  restamp("\nODOM 1.000000 ", "\nODOM 0.974000 ");  // the record before it is at 0.98
  restamp("\nLASER 1.500000 ", "\nLASER 7.42699e-313 ");
  WriteText(dir / "log/log.tsv", tsv);
  ASSERT_EQ(RunCommand(Bin() + " info " + (dir / "log"), &out), 0) << out;
  EXPECT_NE(out.find("clock: 1 stamp out of order by at most 6 ms, kept in file order"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("clock: 1 stamp unusable (1 denormal); replaced from the neighbouring"),
            std::string::npos)
      << out;
  // build says so too, and a staging directory left by a killed run is cleaned up.
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string stale = dir / (".maps.partial-" + std::to_string(dead));
  fs::create_directories(stale);
  ASSERT_EQ(RunCommand(Bin() + " build " + (dir / "log") + " -o " + (dir / "maps") + " -q", &out),
            0)
      << out;
  EXPECT_NE(out.find("removed the stale staging directory " + stale), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_NE(out.find("clock note"), std::string::npos) << out;
  const std::string report = omninav::testing::ReadText(dir / "maps/report.json");
  EXPECT_NE(report.find("\"state\": \"held\""), std::string::npos);
  EXPECT_NE(report.find("\"state\": \"repaired\""), std::string::npos);
}

TEST(CliTest, BadRecordIsExitTwoWithFileAndLine) {
  TempDir dir;
  std::string out;
  fs::create_directory(dir / "log");
  WriteText(dir / "log/sensors.yaml", io::SensorConfigToYaml(SensorConfig{}));
  WriteText(dir / "log/log.tsv", "ODOM 0.0 0 0 0\nLASER 0.1 2 1.0 2.0\n");
  EXPECT_EQ(RunCommand(Bin() + " info " + (dir / "log"), &out), 2);
  EXPECT_NE(out.find(dir / "log/log.tsv:2: wrong beam count 2"), std::string::npos) << out;
  // With --skip-bad it reads on and counts.
  EXPECT_EQ(RunCommand(Bin() + " info --skip-bad " + (dir / "log"), &out), 0) << out;
  EXPECT_NE(out.find("skipped:   1 bad record(s), first at line 2"), std::string::npos) << out;
}

TEST(CliTest, WrongSensorsKeyIsExitTwo) {
  TempDir dir;
  std::string out;
  WriteText(dir / "s.yaml", io::SensorConfigToYaml(SensorConfig{}) + "  exposure: 3\n");
  EXPECT_EQ(RunCommand(Bin() + " simulate " + ShortWorld(dir) + " -o " + (dir / "log") +
                           " --sensors " + (dir / "s.yaml"),
                       &out),
            2);
  EXPECT_NE(out.find("unknown key 'stereo.exposure'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "log"));
}

TEST(CliTest, ExistingOutputIsExitTwoAndUntouched) {
  TempDir dir;
  std::string out;
  fs::create_directory(dir / "log");
  EXPECT_EQ(RunCommand(Bin() + " simulate " + ShortWorld(dir) + " -o " + (dir / "log"), &out), 2);
  EXPECT_NE(out.find("already exists"), std::string::npos) << out;
  EXPECT_TRUE(fs::is_empty(dir / "log"));
  EXPECT_EQ(
      RunCommand(Bin() + " simulate " + ShortWorld(dir) + " -o " + (dir / "log") + " --force -q",
                 &out),
      0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "log/log.tsv"));
}

TEST(CliTest, MissingFileAndUsageErrors) {
  std::string out;
  EXPECT_EQ(RunCommand(Bin() + " info /nonexistent/log", &out), 2);
  EXPECT_NE(out.find("/nonexistent/log: no such file or directory"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Bin() + " info", &out), 64);
  EXPECT_EQ(RunCommand(Bin() + " frobnicate", &out), 64);
}

TEST(CliTest, BundledSampleIsALabLogWithTruth) {
  std::string out;
  ASSERT_EQ(RunCommand(Bin() + " info " + SourcePath("data/sample"), &out), 0) << out;
  EXPECT_NE(out.find("truth:     yes"), std::string::npos) << out;
  EXPECT_NE(out.find("STEREO"), std::string::npos);
}

TEST(CliTest, EgomotionOnTheSampleWritesPairsTrajectoriesAndASummary) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Bin() + " egomotion " + SourcePath("data/sample") + " -o " + (dir / "ego") +
                           " --method features -q",
                       &out),
            0)
      << out;
  EXPECT_NE(out.find("success (within 10 cm and 2 deg): 100.0%"), std::string::npos) << out;
  for (const char* f : {"pairs.csv", "trajectory.tum", "odometry.tum", "reference.tum",
                        "summary.txt", "trajectory.png"}) {
    EXPECT_TRUE(fs::exists(dir / ("ego/" + std::string(f)))) << f;
  }
  // The baselines ran on the same pairs: PCL ICP from identity, from odometry, odometry.
  EXPECT_NE(out.find("PCL ICP from identity (0.5 m) 100.0%, from odometry (0.2 m) 100.0%"),
            std::string::npos)
      << out;
  // Fig. 9: a white plot with the three trajectories in their colours.
  const cv::Mat plot = cv::imread(dir / "ego/trajectory.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(plot.empty());
  EXPECT_EQ(plot.cols, 900);
  int estimate_px = 0, reference_px = 0;
  for (int v = 0; v < plot.rows; ++v) {
    for (int u = 0; u < plot.cols; ++u) {
      const cv::Vec3b p = plot.at<cv::Vec3b>(v, u);  // BGR
      estimate_px += p[0] > 180 && p[1] < 100 && p[2] < 80;
      reference_px += p[1] > 120 && p[0] < 60 && p[2] < 60;
    }
  }
  EXPECT_GT(estimate_px, 300);
  EXPECT_GT(reference_px, 50);  // mostly under the estimate, which is drawn last
  ASSERT_EQ(RunCommand(Bin() + " egomotion " + SourcePath("data/sample") + " -o " +
                           (dir / "fused") + " --odom fuse --no-baselines -q",
                       &out),
            0)
      << out;
  EXPECT_NE(out.find("odometry fuse"), std::string::npos) << out;
  EXPECT_NE(out.find("success (within 10 cm and 2 deg): 100.0%"), std::string::npos) << out;
  // One CSV row per scan pair (the sample has 518 scans) under a header.
  std::string csv = omninav::testing::ReadText(dir / "ego/pairs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 518);
  EXPECT_EQ(RunCommand(Bin() + " egomotion " + SourcePath("data/sample") + " -o " + (dir / "ego2") +
                           " --method magic",
                       &out),
            64);
  EXPECT_FALSE(fs::exists(dir / "ego2"));
}

}  // namespace
}  // namespace omninav
