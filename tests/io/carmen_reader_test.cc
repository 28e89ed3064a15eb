#include "omninav/io/carmen_reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"

namespace omninav::io {
namespace {

using omninav::testing::ReadText;
using omninav::testing::TempDir;
using omninav::testing::WriteText;

std::string Flaser(int n, double first_range, double x, double t) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s += " " + std::to_string(first_range + 0.01 * i);
  char tail[200];
  std::snprintf(tail, sizeof(tail), " %.3f 0.5 0.1 %.3f 0.5 0.1 %.3f host %.3f\n", x, x, t, t);
  return s + tail;
}

const std::string kLog =
    "# a comment\n"
    "PARAM robot_frontlaser_offset 0.12 host 0\n"
    "PARAM robot_front_laser_max 80.99 host 0\n"
    "ODOM 0.1 0.2 0.3 0 0 0 10.0 host 10.0\n" +
    Flaser(180, 1.0, 1.0, 10.05) +
    "ODOM 1.0 0.5 0.1 0 0 0 7.9 host 7.9\n"  // corrected-log artefact
    "NEFF 10\n"
    "ODOM 0.2 0.2 0.3 0 0 0 10.1 host 10.1\n" +
    Flaser(180, 2.0, 1.1, 10.15);

TEST(CarmenReaderTest, ReadsScansOdometryAndReferencePoses) {
  TempDir dir;
  WriteText(dir / "a.log", kLog);
  CarmenReader reader(dir / "a.log");
  const SensorConfig& s = reader.sensors();
  EXPECT_FALSE(s.has_stereo);
  EXPECT_EQ(s.lrf.beams, 180);
  EXPECT_DOUBLE_EQ(s.lrf.angle_min_rad, -M_PI / 2.0);
  EXPECT_DOUBLE_EQ(s.lrf.angle_increment_rad, M_PI / 180.0);
  EXPECT_DOUBLE_EQ(s.lrf.mount.x, 0.12);
  EXPECT_NEAR(s.lrf.range_max_m, 80.98, 1e-9);
  std::vector<Record> records;
  while (auto r = reader.Next()) records.push_back(*r);
  ASSERT_EQ(records.size(), 6u);  // ODOM, TRUTH, LASER, ODOM, TRUTH, LASER
  EXPECT_NEAR(std::get<OdomRecord>(records[0]).odom_T_robot.x, 0.1, 1e-12);
  // FLASER's pose is the laser's (1.0, 0.5, 0.1); the robot's is 0.12 m behind it.
  const Pose2& reference = std::get<TruthRecord>(records[1]).world_T_robot;
  EXPECT_NEAR(reference.x, 1.0 - 0.12 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(reference.y, 0.5 - 0.12 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(reference.theta, 0.1, 1e-12);
  EXPECT_NEAR(std::get<TruthRecord>(records[1]).time_s, 10.05, 1e-12);
  const auto& scan = std::get<LaserRecord>(records[2]);
  ASSERT_EQ(scan.ranges_m.size(), 180u);
  EXPECT_NEAR(scan.ranges_m[10], 1.1, 1e-9);
  EXPECT_NEAR(std::get<OdomRecord>(records[3]).time_s, 10.1, 1e-12);
  EXPECT_EQ(reader.dropped_count(), 1);  // the ODOM repeating the first scan's pose
  EXPECT_EQ(reader.skipped_count(), 0);
}

TEST(CarmenReaderTest, ReadsGzippedLogsTransparently) {
  TempDir dir;
  gzFile f = gzopen((dir / "a.log.gz").c_str(), "wb");
  gzwrite(f, kLog.data(), static_cast<unsigned>(kLog.size()));
  gzclose(f);
  CarmenReader reader(dir / "a.log.gz");
  int scans = 0;
  while (auto r = reader.Next()) scans += std::holds_alternative<LaserRecord>(*r);
  EXPECT_EQ(scans, 2);
}

TEST(CarmenReaderTest, ATruncatedGzipIsBadInputNamingTheFile) {
  TempDir dir;
  gzFile f = gzopen((dir / "a.log.gz").c_str(), "wb");
  gzwrite(f, kLog.data(), static_cast<unsigned>(kLog.size()));
  gzclose(f);
  const std::string whole = ReadText(dir / "a.log.gz");
  WriteText(dir / "cut.log.gz", whole.substr(0, whole.size() / 2));
  try {
    CarmenReader reader(dir / "cut.log.gz");
    while (reader.Next()) {
    }
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cut.log.gz"), std::string::npos) << what;
    EXPECT_NE(what.find("gzip"), std::string::npos) << what;
  }
}

TEST(CarmenReaderTest, ReadsRobotLaser1) {
  TempDir dir;
  // type start fov res max acc mode n r1..r3 m laser(x y th) robot(x y th) tv rv fs ss ta t h lt
  WriteText(dir / "r.log",
            "ROBOTLASER1 0 -1.0 2.0 1.0 20.0 0.01 0 3 1.0 2.0 3.0 0 "
            "1.2 2.0 0.0 1.0 2.0 0.0 0 0 0 0 0 5.5 host 5.5\n");
  CarmenReader reader(dir / "r.log");
  EXPECT_EQ(reader.sensors().lrf.beams, 3);
  EXPECT_DOUBLE_EQ(reader.sensors().lrf.angle_min_rad, -1.0);
  EXPECT_DOUBLE_EQ(reader.sensors().lrf.range_max_m, 20.0);
  EXPECT_NEAR(reader.sensors().lrf.mount.x, 0.2, 1e-12);
  auto truth = reader.Next();
  ASSERT_TRUE(truth && std::holds_alternative<TruthRecord>(*truth));
  EXPECT_NEAR(std::get<TruthRecord>(*truth).time_s, 5.5, 1e-12);
  auto scan = reader.Next();
  ASSERT_TRUE(scan && std::holds_alternative<LaserRecord>(*scan));
  EXPECT_NEAR(std::get<LaserRecord>(*scan).ranges_m[2], 3.0, 1e-12);
}

TEST(CarmenReaderTest, ATruncatedScanNamesFileAndLine) {
  TempDir dir;
  std::string log = kLog + "FLASER 180 1 2 3\n";
  WriteText(dir / "bad.log", log);
  CarmenReader reader(dir / "bad.log");
  try {
    while (reader.Next()) {
    }
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 10);
    EXPECT_NE(std::string(e.what()).find("truncated FLASER"), std::string::npos) << e.what();
  }
}

TEST(CarmenReaderTest, ALogWithoutScansIsRejected) {
  TempDir dir;
  WriteText(dir / "odom.log", "ODOM 0 0 0 0 0 0 1.0 host 1.0\n");
  EXPECT_THROW(CarmenReader{dir / "odom.log"}, InputError);
}

}  // namespace
}  // namespace omninav::io
