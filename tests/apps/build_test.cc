// `omninav build` end to end: every output opens with its own library, the pose sources
// compare as they should, bad input leaves nothing behind, Ctrl-C keeps a partial map.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "helpers/test_helpers.h"
#include "omninav/io/bag.h"
#include "omninav/io/map_server.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using omninav::testing::ReadText;
using omninav::testing::RunCommand;
using omninav::testing::SourcePath;
using omninav::testing::TempDir;
using omninav::testing::WriteText;

std::string Bin() { return OMNINAV_BINARY; }

json Report(const std::string& dir) { return json::parse(ReadText(dir + "/report.json")); }

// Nothing in `parent` but what was there: no staging directory left behind.
size_t Entries(const std::string& parent) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(parent), {}));
}

// A copy of the bundled sample that a test may spoil.
std::string CopySample(const TempDir& dir) {
  const std::string copy = dir / "log";
  fs::copy(SourcePath("data/sample"), copy, fs::copy_options::recursive);
  return copy;
}

TEST(BuildTest, TheSampleGivesEveryOutputAndEachOpensWithItsLibrary) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(
      RunCommand(Bin() + " build " + SourcePath("data/sample") + " -o " + (dir / "maps"), &out), 0)
      << out;
  EXPECT_NE(out.find("maps in " + (dir / "maps")), std::string::npos) << out;
  EXPECT_NE(out.find("real time"), std::string::npos) << out;  // throughput in the summary
  EXPECT_EQ(out.find(" done."), std::string::npos) << out;     // OctoMap's chatter silenced
  const std::string m = dir / "maps";
  // OctoMap: a tree at the map's 5 cm with occupied leaves.
  octomap::OcTree tree(m + "/map.bt");
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.05);
  long occupied = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    occupied += tree.isNodeOccupied(*it);
  EXPECT_GT(occupied, 1000);
  // PCL: the obstacle cloud.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(m + "/obstacles.pcd", cloud), 0);
  // Every point of the cloud is the centre of an occupied voxel of the tree.
  ASSERT_GT(cloud.size(), 1000u);
  long in_occupied = 0;
  for (size_t i = 0; i < cloud.size(); i += 97) {
    const auto* node = tree.search(cloud[i].x, cloud[i].y, cloud[i].z);
    in_occupied += node != nullptr && tree.isNodeOccupied(node);
  }
  EXPECT_EQ(in_occupied, static_cast<long>((cloud.size() + 96) / 97));
  // map_server: PGM + YAML, values 254 / 0 / 205, the same grid for every layer.
  for (const char* layer : {"freespace", "stereo", "lrf"}) {
    const io::GrayMap g = io::ReadMapServer(m + "/" + layer + ".yaml");
    EXPECT_DOUBLE_EQ(g.resolution_m, 0.05) << layer;
    EXPECT_GT(g.width, 200) << layer;
    const cv::Mat pgm = cv::imread(m + "/" + layer + ".pgm", cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(pgm.empty()) << layer;
    EXPECT_EQ(pgm.type(), CV_8UC1);
    EXPECT_EQ(pgm.cols, g.width);
  }
  const cv::Mat free_pgm = cv::imread(m + "/freespace.pgm", cv::IMREAD_UNCHANGED);
  std::set<int> values;
  for (int v = 0; v < free_pgm.rows; ++v) {
    for (int u = 0; u < free_pgm.cols; ++u) values.insert(free_pgm.at<uint8_t>(v, u));
  }
  EXPECT_EQ(values, (std::set<int>{0, 205, 254}));
  const std::string yaml = ReadText(m + "/freespace.yaml");
  for (const char* key : {"image: freespace.pgm", "resolution:", "origin:", "negate: 0",
                          "occupied_thresh:", "free_thresh:"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
  const cv::Mat heights = cv::imread(m + "/height_mean.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(heights.type(), CV_16UC1);
  double hmax = 0;
  cv::minMaxLoc(heights, nullptr, &hmax);
  EXPECT_GT(hmax, 500);  // walls and cabinets: mean heights above half a metre, in mm
  for (const char* png : {"panel.png", "trajectory.png"}) {
    EXPECT_FALSE(cv::imread(m + "/" + png).empty()) << png;
  }
  // TUM: one line per scan for the poses, per ODOM / TRUTH record for the others.
  const std::string tum = ReadText(m + "/trajectory.tum");
  EXPECT_EQ(std::count(tum.begin(), tum.end(), '\n'), 518);
  EXPECT_TRUE(fs::exists(m + "/odometry.tum"));
  EXPECT_TRUE(fs::exists(m + "/reference.tum"));
  // The report: inputs, counts, timings, ego-motion and map accuracy.
  const json r = Report(m);
  EXPECT_FALSE(r["partial"].get<bool>());
  EXPECT_EQ(r["inputs"]["pose_source"], "slam");  // the default
  EXPECT_EQ(r["pose_graph"]["nodes"].get<long>(), 518);
  EXPECT_TRUE(r["pose_graph"]["converged"].get<bool>());
  EXPECT_TRUE(r.contains("pose_errors_online"));
  EXPECT_EQ(r["counts"]["lrf_scans"].get<long>(), 518);
  EXPECT_EQ(r["counts"]["stereo_frames"].get<long>(), 130);
  EXPECT_NE(r["config_effective_yaml"].get<std::string>().find("visibility: cell"),
            std::string::npos);
  EXPECT_GT(r["timings"]["stereo_update"]["median_ms"].get<double>(), 0.0);
  EXPECT_GT(r["timings"]["faster_than_real_time"].get<double>(), 0.0);  // speed: bench, not tests
  EXPECT_EQ(r["egomotion"]["pairs"].get<long>(), 517);
  EXPECT_DOUBLE_EQ(r["pose_errors"]["success_share"].get<double>(), 1.0);
  EXPECT_LT(r["pose_errors"]["end_error_m"].get<double>(), 0.02 * 17.1);
  EXPECT_GT(r["map_accuracy"]["free_coverage"].get<double>(), 0.8);
}

TEST(BuildTest, TheDefaultPosesMapAsSafelyAsTruthAndBeatOdometry) {
  TempDir dir;
  std::string out;
  double false_free[4];
  const char* sources[4] = {"truth", "slam", "egomotion", "odometry"};
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(RunCommand(Bin() + " build " + SourcePath("data/sample") + " -q -o " +
                             (dir / sources[i]) + " --pose " + sources[i],
                         &out),
              0)
        << out;
    false_free[i] = Report(dir / sources[i])["map_accuracy"]["false_free_share"].get<double>();
  }
  EXPECT_LT(false_free[0], 0.01);  // truth poses: the mapping issue's figure
  // The default (slam) and the online poses: within a tenth of a point of truth's.
  EXPECT_NEAR(false_free[1], false_free[0], 0.001);
  EXPECT_NEAR(false_free[2], false_free[0], 0.001);
  EXPECT_GT(false_free[3], 0.2);  // odometry drift smears the walls
}

// Along a plain corridor the scans fix next to nothing in the direction of travel; odometry
// does, and the default pose source takes it there where the log has it (`egomotion.odometry:
// auto`, fill in build). With the scans alone seed 5's poses fell 1 m behind while the robot
// sped up from rest and ended 2.2 m off (ATE 0.53 m); with fill 0.34 m (ATE 0.08 m).
TEST(BuildTest, TheDefaultPosesTakeTheCorridorsLengthFromOdometry) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Bin() + " simulate " + SourcePath("data/worlds/corridor.yaml") + " -o " +
                           (dir / "log") + " --seed 5 -q",
                       &out),
            0)
      << out;
  ASSERT_EQ(RunCommand(Bin() + " build " + (dir / "log") + " -q -o " + (dir / "maps"), &out), 0)
      << out;
  const json r = Report(dir / "maps");
  EXPECT_LT(r["pose_errors"]["end_error_m"].get<double>(), 0.6) << r["pose_errors"].dump();
  EXPECT_LT(r["pose_errors"]["ate_m"].get<double>(), 0.15);
}

// A robot integrator's path: the bundled sample as a ROS bag (`omninav convert`) maps exactly
// as the log itself, with the default pose source.
TEST(BuildTest, TheSampleAsABagMapsAsTheLogDoes) {
  if (!io::BagSupport()) GTEST_SKIP() << "built without ROS 1";
  TempDir dir;
  std::string out;
  ASSERT_EQ(
      RunCommand(Bin() + " convert " + SourcePath("data/sample") + " -o " + (dir / "sample.bag"),
                 &out),
      0)
      << out;
  for (const std::string& log : {SourcePath("data/sample"), dir / "sample.bag"}) {
    const std::string maps = dir / (log == SourcePath("data/sample") ? "from_log" : "from_bag");
    ASSERT_EQ(RunCommand(Bin() + " build " + log + " -q -o " + maps, &out), 0) << out;
  }
  const json a = Report(dir / "from_log"), b = Report(dir / "from_bag");
  EXPECT_EQ(a["map_accuracy"]["false_free_share"], b["map_accuracy"]["false_free_share"]);
  EXPECT_EQ(a["map_accuracy"]["free_coverage"], b["map_accuracy"]["free_coverage"]);
  for (const char* pgm : {"freespace.pgm", "stereo.pgm", "lrf.pgm"}) {
    EXPECT_EQ(ReadText(dir / ("from_log/" + std::string(pgm))),
              ReadText(dir / ("from_bag/" + std::string(pgm))))
        << pgm;
  }
}

// Every fault of the simulator at once on the full-rate lab: build finishes, its report
// names each, and the map stays as safe as the mapping issue asks (false-free <= 1% with
// truth poses).
TEST(BuildTest, SensorFaultsAreReportedAndTheMapStaysSafe) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Bin() + " simulate " + SourcePath("data/worlds/lab.yaml") + " -q -o " +
                           (dir / "log") +
                           " --fault lrf-dropout --fault stereo-blackout --fault stuck-wheel "
                           "--fault jitter",
                       &out),
            0)
      << out;
  const auto number_after = [&](const std::string& what) {
    const size_t at = out.find(what);
    return at == std::string::npos ? -1L : std::stol(out.substr(out.rfind(' ', at - 2) + 1));
  };
  const long dropped = number_after(" LRF scans dropped");
  const long blacked = number_after(" stereo frames blacked out");
  ASSERT_GT(dropped, 0) << out;
  ASSERT_GT(blacked, 0) << out;
  ASSERT_EQ(RunCommand(Bin() + " build " + (dir / "log") + " -o " + (dir / "maps"), &out), 0)
      << out;
  EXPECT_NE(out.find("sensor note"), std::string::npos) << out;
  const json r = Report(dir / "maps");
  const json& h = r["sensor_health"];
  EXPECT_EQ(h["stereo"]["blank_frames_left_out"].get<long>(), blacked);
  EXPECT_EQ(r["counts"]["stereo_frames_blank"].get<long>(), blacked);
  EXPECT_EQ(r["counts"]["stereo_frames"].get<long>(), h["stereo"]["records"].get<long>());
  EXPECT_GT(h["lrf"]["gaps"].get<long>(), 0);
  EXPECT_NEAR(h["lrf"]["missing_records"].get<double>(), dropped, 0.2 * dropped);
  EXPECT_NEAR(h["lrf"]["stamp_jitter_s"].get<double>(), 0.01, 0.003);
  EXPECT_NEAR(h["stereo"]["stamp_jitter_s"].get<double>(), 0.01, 0.003);
  // The stuck wheel (20 s to 30 s) is found against the ego-motion.
  bool wheel = false;
  for (const auto& iv : h["odometry"]["intervals_s"]) {
    wheel |= iv[0].get<double>() <= 21.0 && iv[1].get<double>() >= 29.0;
  }
  EXPECT_TRUE(wheel) << h["odometry"].dump();
  // The mapping issue's figure (truth poses): the faults leave the map safe.
  ASSERT_EQ(
      RunCommand(Bin() + " build " + (dir / "log") + " -q --pose truth -o " + (dir / "t"), &out), 0)
      << out;
  const json t = Report(dir / "t");
  EXPECT_LT(t["map_accuracy"]["false_free_share"].get<double>(), 0.01);
  EXPECT_GT(t["map_accuracy"]["free_coverage"].get<double>(), 0.8);
}

TEST(BuildTest, WindowAndFrameClouds) {
  TempDir dir;
  std::string out;
  const std::string m = dir / "maps";
  ASSERT_EQ(RunCommand(Bin() + " build " + SourcePath("data/sample") +
                           " -q --window --save-clouds" + " --pose truth -o " + m,
                       &out),
            0)
      << out;
  // The final robot-centred 200 x 200 window, round the robot's last cell.
  const io::GrayMap g = io::ReadMapServer(m + "/freespace.yaml");
  EXPECT_EQ(g.width, 200);
  EXPECT_EQ(g.height, 200);
  const json r = Report(m);
  const std::vector<double> last = [&] {
    const std::string tum = ReadText(m + "/trajectory.tum");
    const size_t start = tum.rfind('\n', tum.size() - 2) + 1;
    std::istringstream in(tum.substr(start));
    double t, x, y;
    in >> t >> x >> y;
    return std::vector<double>{x, y};
  }();
  EXPECT_NEAR(g.origin_x_m + 100 * g.resolution_m, last[0], 0.1);
  EXPECT_NEAR(g.origin_y_m + 100 * g.resolution_m, last[1], 0.1);
  // One world-frame cloud per stereo frame, listed with its pose.
  const std::string frames = ReadText(m + "/clouds/frames.tsv");
  EXPECT_EQ(std::count(frames.begin(), frames.end(), '\n'), 1 + 130);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(m + "/clouds/000064.pcd", cloud), 0);
  EXPECT_GT(cloud.size(), 5000u);  // 82% of the 360 x 50 pixels match in the lab
  float zmax = -1e9f;
  for (const auto& p : cloud) zmax = std::max(zmax, p.z);
  EXPECT_GT(zmax, 1.0f);  // walls above the camera's horizon
  EXPECT_TRUE(r["inputs"]["save_clouds"].get<bool>());
}

TEST(BuildTest, BadInputIsExitTwoWithOneLineAndNoOutput) {
  TempDir dir;
  std::string out;
  auto expect_refused = [&](const std::string& log, const std::string& out_dir,
                            const std::string& message) {
    const size_t before = Entries(fs::path(out_dir).parent_path().string());
    EXPECT_EQ(RunCommand(Bin() + " build " + log + " -q -o " + out_dir, &out), 2) << out;
    EXPECT_NE(out.find(message), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_FALSE(fs::exists(out_dir));
    EXPECT_EQ(Entries(fs::path(out_dir).parent_path().string()), before) << "left behind";
  };
  expect_refused(dir / "nowhere", dir / "a", dir / "nowhere");
  // A log with no LRF records.
  const std::string log = CopySample(dir);
  std::string text = ReadText(log + "/log.tsv");
  std::string kept;
  for (size_t pos = 0; pos < text.size();) {
    const size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos + 1);
    if (line.rfind("LASER", 0) != 0) kept += line;
    pos = end + 1;
  }
  WriteText(log + "/log.tsv", kept);
  expect_refused(log, dir / "b", "has no LASER records");
  WriteText(log + "/log.tsv", "");  // an empty log
  expect_refused(log, dir / "b2", "has no LASER records");
  // A log with a single scan: no trajectory to optimise (--pose egomotion maps it).
  const size_t first_laser = text.find("\nLASER ") + 1;
  WriteText(log + "/log.tsv",
            text.substr(0, first_laser) +
                text.substr(first_laser, text.find('\n', first_laser) - first_laser + 1));
  expect_refused(log, dir / "b3", "too short to optimise");
  // An existing output is refused before the poses are tracked (which would fail here, and
  // take minutes on a long log).
  fs::create_directory(dir / "kept3");
  EXPECT_EQ(RunCommand(Bin() + " build " + log + " -q -o " + (dir / "kept3"), &out), 2) << out;
  EXPECT_NE(out.find("already exists"), std::string::npos) << out;
  WriteText(log + "/log.tsv", text);
  // A sensors.yaml with a wrong key.
  const std::string sensors = ReadText(log + "/sensors.yaml");
  WriteText(log + "/sensors.yaml", sensors + "shutter: 3\n");
  expect_refused(log, dir / "c", "unknown key 'shutter'");
  WriteText(log + "/sensors.yaml", sensors);
  // A corrupt disparity PNG.
  WriteText(log + "/stereo/000003.png", "not a PNG at all");
  expect_refused(log, dir / "d", "000003.png");
  fs::copy_file(SourcePath("data/sample/stereo/000003.png"), log + "/stereo/000003.png",
                fs::copy_options::overwrite_existing);
  // An output that cannot be made: its parent is a file.
  WriteText(dir / "file", "x");
  EXPECT_EQ(RunCommand(Bin() + " build " + log + " -q -o " + (dir / "file") + "/maps", &out), 2)
      << out;
  EXPECT_FALSE(fs::exists(dir / "file/maps"));
  // An existing output without --force: untouched.
  fs::create_directory(dir / "kept");
  EXPECT_EQ(RunCommand(Bin() + " build " + log + " -q -o " + (dir / "kept"), &out), 2) << out;
  EXPECT_NE(out.find("already exists"), std::string::npos) << out;
  EXPECT_TRUE(fs::is_empty(dir / "kept"));
}

TEST(BuildTest, CtrlCWritesThePartialMapsMarkedPartial) {
  TempDir dir;
  const std::string maps = dir / "maps";
  int err[2];
  ASSERT_EQ(pipe(err), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(err[1], STDERR_FILENO);
    close(err[0]);
    const std::string log = SourcePath("data/sample");
    execl(OMNINAV_BINARY, "omninav", "build", log.c_str(), "-o", maps.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(err[1]);
  // A progress line comes at the mapping pass's first frame, then twice a second (stderr is
  // no terminal): interrupt after the first, while the pass runs.
  std::string seen;
  char buf[256];
  ssize_t n;
  while (seen.find("build:") == std::string::npos && (n = read(err[0], buf, sizeof(buf))) > 0) {
    seen.append(buf, static_cast<size_t>(n));
  }
  kill(pid, SIGINT);
  while ((n = read(err[0], buf, sizeof(buf))) > 0) seen.append(buf, static_cast<size_t>(n));
  close(err[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << seen;
  EXPECT_NE(seen.find("partial"), std::string::npos) << seen;
  const json r = Report(maps);
  EXPECT_TRUE(r["partial"].get<bool>());
  const long scans = r["counts"]["lrf_scans"].get<long>();
  EXPECT_GT(scans, 0);
  EXPECT_LT(scans, 518);
  octomap::OcTree tree(maps + "/map.bt");  // the maps so far, whole
  EXPECT_GT(tree.size(), 0u);
  EXPECT_FALSE(cv::imread(maps + "/freespace.pgm", cv::IMREAD_UNCHANGED).empty());
}

}  // namespace
}  // namespace omninav
