// `omninav navigate` end to end: the outcome report, the recorded log that `build` accepts,
// the video, and the live window under Xvfb (a screenshot of the display must show the maps).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "helpers/test_helpers.h"
#include "omninav/io/live_input.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;
using omninav::testing::ReadText;
using omninav::testing::RunCommand;
using omninav::testing::SourcePath;
using omninav::testing::TempDir;

std::string Bin() { return OMNINAV_BINARY; }

// Pixels of the view's colours: the robot (red), the path (green), free space (white).
struct Colours {
  long red = 0, green = 0, white = 0;
};
Colours Count(const cv::Mat& img) {
  Colours c;
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);  // BGR
      c.red += p[2] > 200 && p[1] < 60 && p[0] < 60;
      c.green += p[1] > 150 && p[0] < 80 && p[2] < 80;
      c.white += p[0] > 245 && p[1] > 245 && p[2] > 245;
    }
  }
  return c;
}

TEST(NavigateCliTest, ReportRecordVideoAndTheRecordedLogBuilds) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(
      RunCommand(Bin() + " navigate --world " + SourcePath("data/worlds/low_before_tall.yaml") +
                     " --seed 3 -q --report " + (dir / "r.json") + " --record " + (dir / "run") +
                     " --video " + (dir / "v.avi"),
                 &out),
      0)
      << out;
  const auto r = nlohmann::json::parse(ReadText(dir / "r.json"));
  EXPECT_EQ(r["outcome"], "reached");
  EXPECT_GT(r["time_s"].get<double>(), 5.0);
  EXPECT_GT(r["path_length_m"].get<double>(), 5.5);
  EXPECT_GT(r["min_clearance_m"].get<double>(), 0.0);
  // The video: one frame per planning cycle, each showing the maps.
  cv::VideoCapture video(dir / "v.avi");
  ASSERT_TRUE(video.isOpened());
  long frames = 0;
  cv::Mat frame, last;
  while (video.read(frame)) {
    ++frames;
    last = frame.clone();
  }
  EXPECT_EQ(frames, r["cycles"].get<long>());
  const Colours c = Count(last);
  EXPECT_GT(c.red, 20);
  EXPECT_GT(c.white, 5000);
  // The recorded run is a log v1 that `build` maps.
  ASSERT_EQ(RunCommand(Bin() + " build " + (dir / "run") + " -q -o " + (dir / "maps"), &out), 0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "maps/freespace.pgm"));
  // Exit status 3 when the goal is not reached (here: too little time).
  EXPECT_EQ(
      RunCommand(Bin() + " navigate --world " + SourcePath("data/worlds/low_before_tall.yaml") +
                     " -q --time-limit 2 --report " + (dir / "t.json"),
                 &out),
      3)
      << out;
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir / "t.json"))["outcome"], "timeout");
}

TEST(NavigateCliTest, LiveInputFromARecordedLogGivesACommandPerScan) {
  TempDir dir;
  std::string out;
  // The sample's records on stdin, two STEREO frames inline as base64 PNGs.
  const std::string sample = SourcePath("data/sample");
  std::istringstream log(ReadText(sample + "/log.tsv"));
  std::string line, stream;
  int inlined = 0;
  while (std::getline(log, line)) {
    if (line.rfind("STEREO", 0) == 0 && inlined < 2) {
      std::istringstream f(line);
      std::string type, t, path;
      f >> type >> t >> path;
      line = "STEREO " + t + " base64:" + io::EncodeBase64(ReadText(sample + "/" + path));
      ++inlined;
    }
    stream += line + "\n";
  }
  omninav::testing::WriteText(dir / "in.tsv", stream);
  ASSERT_EQ(RunCommand("cat " + (dir / "in.tsv") + " | " + Bin() + " navigate --input - -q" +
                           " --input-dir " + sample + " --sensors " + sample + "/sensors.yaml" +
                           " --goal 17.5,0 > " + (dir / "cmd.txt"),
                       &out),
            0)
      << out;
  std::istringstream cmds(ReadText(dir / "cmd.txt"));
  long n = 0, corridor = 0, driving = 0;
  double last_t = -1;
  while (std::getline(cmds, line)) {
    std::istringstream f(line);
    std::string tag;
    double t, v, w;
    ASSERT_TRUE(static_cast<bool>(f >> tag >> t >> v >> w)) << line;
    EXPECT_EQ(tag, "CMD");
    EXPECT_GT(t, last_t);
    last_t = t;
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 0.6 + 1e-9);
    EXPECT_LE(std::fabs(w), 1.0 + 1e-9);
    ++n;
    // In the corridor (30-45 s) the way to the goal is straight on: drive, hardly turn.
    if (t > 30 && t < 45) {
      ++corridor;
      driving += v > 0.25 && std::fabs(w) < 0.2;  // 0.3 m/s at least: half speed when in doubt
    }
  }
  EXPECT_EQ(n, 518);  // one per LASER record
  EXPECT_GT(corridor, 140);
  EXPECT_GT(driving, corridor * 95 / 100);
  // A bad record: exit 2, naming stdin and its line.
  omninav::testing::WriteText(dir / "bad.tsv", "ODOM 0 0 0 0\nLASER 0.1 3 1 2 3\n");
  EXPECT_EQ(
      RunCommand("cat " + (dir / "bad.tsv") + " | " + Bin() + " navigate --input - -q --goal 1,0",
                 &out),
      2);
  EXPECT_NE(out.find("stdin:2"), std::string::npos) << out;
  EXPECT_NE(out.find("wrong beam count 3"), std::string::npos) << out;
  // Image pairs are for logs: the live input refuses them.
  omninav::testing::WriteText(dir / "pair.tsv", "ODOM 0 0 0 0\nSTEREO_PAIR 0.1 a.png b.png\n");
  EXPECT_EQ(
      RunCommand("cat " + (dir / "pair.tsv") + " | " + Bin() + " navigate --input - -q --goal 1,0",
                 &out),
      2);
  EXPECT_NE(out.find("stdin:2: STEREO_PAIR: the live input takes disparity images"),
            std::string::npos)
      << out;
}

TEST(NavigateCliTest, TheLiveWindowShowsTheMapsUnderXvfb) {
  TempDir dir;
  std::string out;
  // The window is on an Xvfb display; paced to the wall clock (--realtime) the run lasts 8 s
  // and the screenshot is taken at 5 s, while the robot drives. It ends by the time limit
  // (exit 3), not at the goal.
  const std::string cmd =
      "xvfb-run -a -s '-screen 0 1400x700x24' sh -c '" + Bin() + " navigate --world " +
      SourcePath("data/worlds/low_before_tall.yaml") + " --view --realtime --time-limit 8 -q & " +
      "pid=$!; sleep 5; import -window root " + (dir / "shot.png") + "; wait $pid'";
  EXPECT_EQ(RunCommand(cmd, &out), 3) << out;
  const cv::Mat shot = cv::imread(dir / "shot.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty()) << out;
  const Colours c = Count(shot);
  EXPECT_GT(c.red, 3 * 20);    // the robot on each of the three panels
  EXPECT_GT(c.green, 3 * 20);  // and the chosen path
  EXPECT_GT(c.white, 20000);   // free space seen so far
}

}  // namespace
}  // namespace omninav
