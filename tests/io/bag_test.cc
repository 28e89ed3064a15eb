// ROS 1 bags: convert a log to a bag and back, read it as a log, and refuse bad bags with
// one message naming the bag, the topic and the message.

#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "bag_messages.h"
#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/bag.h"
#include "omninav/io/convert.h"
#include "omninav/io/sensor_config_io.h"

namespace fs = std::filesystem;

namespace omninav::io {
namespace {

using omninav::testing::SourcePath;
using omninav::testing::TempDir;

// Every record of a log, per stream in order.
std::map<size_t, std::vector<Record>> ReadAll(const std::string& path,
                                              const ReadOptions& options = {}) {
  std::map<size_t, std::vector<Record>> out;
  auto source = OpenLog(path, options);
  while (auto r = source->Next()) out[r->index()].push_back(*r);
  return out;
}

// Expects the two logs' records equal: times to the nanosecond, LRF ranges exactly (a
// LaserScan's ranges are float32, the log's decimals fit), disparities exactly, poses to 1e-9.
void ExpectSameRecords(const std::map<size_t, std::vector<Record>>& a,
                       const std::map<size_t, std::vector<Record>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [stream, records] : a) {
    const std::vector<Record>& other = b.at(stream);
    ASSERT_EQ(records.size(), other.size()) << "stream " << stream;
    for (size_t i = 0; i < records.size(); ++i) {
      // ros::Time keeps nanoseconds: the log's microseconds survive, not the last bit.
      ASSERT_NEAR(RecordTime(records[i]), RecordTime(other[i]), 1e-9) << stream << " #" << i;
      if (const auto* l = std::get_if<LaserRecord>(&records[i])) {
        const auto& m = std::get<LaserRecord>(other[i]);
        ASSERT_EQ(l->ranges_m.size(), m.ranges_m.size());
        // float32 in the bag, read back as the shortest decimal that rounds to it: the
        // log's 0.1 mm decimals come back exactly.
        for (size_t k = 0; k < l->ranges_m.size(); ++k) EXPECT_EQ(l->ranges_m[k], m.ranges_m[k]);
      } else if (const auto* s = std::get_if<StereoRecord>(&records[i])) {
        EXPECT_EQ(s->disparity.data, std::get<StereoRecord>(other[i]).disparity.data) << i;
      } else if (const auto* o = std::get_if<OdomRecord>(&records[i])) {
        const Pose2& p = std::get<OdomRecord>(other[i]).odom_T_robot;
        EXPECT_NEAR(o->odom_T_robot.x, p.x, 1e-9);
        EXPECT_NEAR(o->odom_T_robot.y, p.y, 1e-9);
        EXPECT_NEAR(o->odom_T_robot.theta, p.theta, 1e-9);
      } else if (const auto* t = std::get_if<TruthRecord>(&records[i])) {
        const Pose2& p = std::get<TruthRecord>(other[i]).world_T_robot;
        EXPECT_NEAR(t->world_T_robot.x, p.x, 1e-9);
        EXPECT_NEAR(t->world_T_robot.theta, p.theta, 1e-9);
      }
    }
  }
}

TEST(BagTest, TheSampleAsABagAndBackLosesNothing) {
  if (!BagSupport()) GTEST_SKIP() << "built without ROS 1";
  TempDir dir;
  const std::string bag = dir / "sample.bag";
  const ConvertResult to_bag = ConvertLog(SourcePath("data/sample"), {}, bag, false);
  EXPECT_EQ(to_bag.to_format, "ROS bag");
  EXPECT_TRUE(fs::exists(dir / "sensors.yaml"));
  EXPECT_TRUE(fs::exists(dir / "truth/occupancy.yaml"));
  const auto original = ReadAll(SourcePath("data/sample"));
  const auto from_bag = ReadAll(bag);
  ExpectSameRecords(original, from_bag);
  // The bag's topics, as `info` lists them.
  auto source = OpenLog(bag);
  std::map<std::string, TopicSummary> topics;
  for (const TopicSummary& t : source->topics()) topics[t.name] = t;
  EXPECT_EQ(topics.at("/scan").type, "sensor_msgs/LaserScan");
  EXPECT_EQ(topics.at("/scan").count, static_cast<long>(original.at(1).size()));
  EXPECT_NEAR(topics.at("/scan").rate_hz, 10.0, 0.01);
  EXPECT_EQ(topics.at("/stereo/disparity").type, "stereo_msgs/DisparityImage");
  EXPECT_EQ(topics.at("/tf_static").count, 1);
  // Back to a log v1: the same records again.
  const std::string back = dir / "back";
  EXPECT_EQ(ConvertLog(bag, {}, back, false).to_format, "log v1");
  ExpectSameRecords(original, ReadAll(back));
  // An existing output is kept without --force.
  EXPECT_THROW(ConvertLog(SourcePath("data/sample"), {}, bag, false), IoError);
}

// The mounts on /tf_static override sensors.yaml's (a robot's URDF is the truth of them).
TEST(BagTest, TheMountsComeFromTfStatic) {
  if (!BagSupport()) GTEST_SKIP() << "built without ROS 1";
  TempDir dir;
  const std::string bag = dir / "sample.bag";
  ConvertLog(SourcePath("data/sample"), {}, bag, false);
  SensorConfig moved = LoadSensorConfig(dir / "sensors.yaml");
  const SensorConfig written = moved;
  moved.lrf.mount = Mount{0.5, 0.1, 0.2, 0.3};
  moved.stereo.mount = Mount{-0.1, 0.0, 1.5, 0.0};
  WriteFileAtomic(dir / "moved.yaml", SensorConfigToYaml(moved));
  ReadOptions options;
  options.sensors_path = dir / "moved.yaml";
  const SensorConfig read = OpenLog(bag, options)->sensors();
  EXPECT_NEAR(read.lrf.mount.x, written.lrf.mount.x, 1e-9);
  EXPECT_NEAR(read.lrf.mount.y, written.lrf.mount.y, 1e-9);
  EXPECT_NEAR(read.lrf.mount.z, written.lrf.mount.z, 1e-9);
  EXPECT_NEAR(read.lrf.mount.yaw, written.lrf.mount.yaw, 1e-9);
  EXPECT_NEAR(read.stereo.mount.z, written.stereo.mount.z, 1e-9);
  EXPECT_NEAR(read.stereo.mount.x, written.stereo.mount.x, 1e-9);
  // The rest of the model is the file's.
  moved.lrf.range_sigma_m = 0.05;
  WriteFileAtomic(dir / "moved.yaml", SensorConfigToYaml(moved));
  EXPECT_NEAR(OpenLog(bag, options)->sensors().lrf.range_sigma_m, 0.05, 1e-12);
}

// LRF scans with the given header stamps, recorded in that order (bag times 0.1 s apart,
// as a recorder receives them), as a bag at `bag` with the sensors.yaml beside it.
void WriteScanBag(const std::vector<double>& stamps, const std::string& bag) {
  SensorConfig sensors;
  sensors.has_stereo = false;
  WriteFileAtomic((fs::path(bag).parent_path() / "sensors.yaml").string(),
                  SensorConfigToYaml(sensors));
  rosbag::Bag out(bag, rosbag::bagmode::Write);
  for (size_t i = 0; i < stamps.size(); ++i) {
    sensor_msgs::LaserScan scan =
        EncodeScan(LaserRecord{0.0, std::vector<double>(181, 2.0)}, sensors.lrf, "laser");
    scan.header.stamp = ros::Time(stamps[i]);
    out.write("/scan", ros::Time(0.1 * (i + 1)), scan);
  }
}

// The message of the InputError that reading the whole bag throws ("" when none).
std::string ReadError(const std::string& bag, const ReadOptions& options = {}) {
  try {
    ReadAll(bag, options);
  } catch (const InputError& e) {
    return e.what();
  } catch (const IoError& e) {
    return std::string("IoError: ") + e.what();
  }
  return "";
}

TEST(BagTest, StampsAreOrderedWithinTheToleranceAndRefusedBeyondIt) {
  if (!BagSupport()) GTEST_SKIP() << "built without ROS 1";
  TempDir dir;
  // 0.35 s arrives after 0.4 s (within the 0.1 s window): put in stamp order.
  WriteScanBag({0.1, 0.2, 0.3, 0.4, 0.35, 0.5, 0.6}, dir / "a.bag");
  std::vector<double> times;
  const auto read = ReadAll(dir / "a.bag");
  for (const Record& r : read.at(1)) times.push_back(RecordTime(r));
  const std::vector<double> sorted = {0.1, 0.2, 0.3, 0.35, 0.4, 0.5, 0.6};
  ASSERT_EQ(times.size(), sorted.size());
  for (size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], sorted[i], 1e-9) << i;
  // 0.1 s arriving after 1.0 s: far out of order, one message naming the bag and the stamp.
  WriteScanBag({0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 0.1, 1.4}, dir / "b.bag");
  const std::string error = ReadError(dir / "b.bag");
  EXPECT_NE(error.find("b.bag"), std::string::npos) << error;
  EXPECT_NE(error.find("LASER stamp 0.1 s"), std::string::npos) << error;
}

TEST(BagTest, BadBagsGetOneClearMessage) {
  if (!BagSupport()) GTEST_SKIP() << "built without ROS 1";
  TempDir dir;
  const std::string bag = dir / "sample.bag";
  ConvertLog(SourcePath("data/sample"), {}, bag, false);
  // A missing topic: the message lists what the bag has.
  ReadOptions missing;
  missing.ros.scan_topic = "/base_scan";
  std::string e = ReadError(bag, missing);
  EXPECT_NE(e.find("no topic /base_scan"), std::string::npos) << e;
  EXPECT_NE(e.find("/scan (sensor_msgs/LaserScan)"), std::string::npos) << e;
  // A topic of the wrong type.
  ReadOptions wrong;
  wrong.ros.scan_topic = "/odom";
  e = ReadError(bag, wrong);
  EXPECT_NE(e.find("topic /odom is nav_msgs/Odometry, expected sensor_msgs/LaserScan"),
            std::string::npos)
      << e;
  // A disparity image of another size than sensors.yaml's: the topic and message index.
  SensorConfig narrow = LoadSensorConfig(dir / "sensors.yaml");
  narrow.stereo.width = 180;
  WriteFileAtomic(dir / "narrow.yaml", SensorConfigToYaml(narrow));
  ReadOptions other;
  other.sensors_path = dir / "narrow.yaml";
  e = ReadError(bag, other);
  EXPECT_NE(e.find("on /stereo/disparity: disparity image 360x50, sensors.yaml says 180x50"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("message "), std::string::npos) << e;
  // A truncated bag, and one with its records overwritten: read errors, not crashes.
  const std::string bytes = ReadWholeFile(bag);
  WriteFileAtomic(dir / "cut.bag", bytes.substr(0, bytes.size() / 2));
  e = ReadError(dir / "cut.bag");
  EXPECT_NE(e.find("cut.bag"), std::string::npos) << e;
  std::string corrupt = bytes;
  for (size_t i = 4096; i < corrupt.size(); i += 977) corrupt[i] = static_cast<char>(0xA5);
  WriteFileAtomic(dir / "corrupt.bag", corrupt);
  e = ReadError(dir / "corrupt.bag");
  EXPECT_NE(e.find("corrupt.bag"), std::string::npos) << e;
  // Damaged chunks (found at opening or while reading): an I/O error naming the bag, not a
  // crash or an "internal error".
  std::string damaged = bytes;
  for (size_t i = damaged.size() / 3; i < damaged.size() / 2; i += 977) {
    damaged[i] = static_cast<char>(0xA5);
  }
  WriteFileAtomic(dir / "damaged.bag", damaged);
  e = ReadError(dir / "damaged.bag");
  EXPECT_EQ(e.find("IoError: " + (dir / "damaged.bag") + ": "), 0u) << e;
  // No sensors.yaml beside the bag and none given.
  TempDir alone;
  fs::copy_file(bag, alone / "x.bag");
  e = ReadError(alone / "x.bag");
  EXPECT_NE(e.find("no sensors.yaml beside the bag"), std::string::npos) << e;
}

}  // namespace
}  // namespace omninav::io
