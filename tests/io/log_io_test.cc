#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"
#include "omninav/io/convert.h"
#include "omninav/io/disparity_png.h"
#include "omninav/io/log_reader.h"
#include "omninav/io/log_writer.h"
#include "omninav/io/record_source.h"
#include "omninav/io/sensor_config_io.h"

namespace omninav::io {
namespace {

using omninav::testing::TempDir;
using omninav::testing::WriteText;

SensorConfig SmallSensors() {
  SensorConfig s;
  s.lrf.beams = 3;
  s.stereo.width = 8;
  s.stereo.height = 4;
  return s;
}

DisparityImage Pattern(int w, int h) {
  DisparityImage img(w, h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) img.at(r, c) = static_cast<uint16_t>(r * 1000 + c * 7);
  return img;
}

TEST(LogIoTest, RoundTripsEveryRecordType) {
  TempDir dir;
  {
    LogWriter w(dir.path(), SmallSensors());
    w.Write(OdomRecord{0.0, Pose2(1.5, -2.25, 0.125)});
    w.Write(TruthRecord{0.0, Pose2(1.5, -2.0, 0.1)});
    w.Write(LaserRecord{0.02, {1.2345, 30.0, 0.5}});
    w.Write(StereoRecord{0.05, "", Pattern(8, 4)});
    w.Close();
  }
  LogReader reader(dir.path());
  EXPECT_EQ(reader.sensors().lrf.beams, 3);
  auto r1 = reader.Next();
  ASSERT_TRUE(r1 && std::holds_alternative<OdomRecord>(*r1));
  EXPECT_NEAR(std::get<OdomRecord>(*r1).odom_T_robot.y, -2.25, 1e-6);
  EXPECT_NEAR(std::get<OdomRecord>(*r1).odom_T_robot.theta, 0.125, 1e-6);
  auto r2 = reader.Next();
  ASSERT_TRUE(r2 && std::holds_alternative<TruthRecord>(*r2));
  EXPECT_NEAR(std::get<TruthRecord>(*r2).world_T_robot.x, 1.5, 1e-6);
  auto r3 = reader.Next();
  ASSERT_TRUE(r3 && std::holds_alternative<LaserRecord>(*r3));
  const auto& scan = std::get<LaserRecord>(*r3);
  EXPECT_NEAR(scan.time_s, 0.02, 1e-6);
  ASSERT_EQ(scan.ranges_m.size(), 3u);
  EXPECT_NEAR(scan.ranges_m[0], 1.2345, 1e-4);
  EXPECT_NEAR(scan.ranges_m[2], 0.5, 1e-4);
  auto r4 = reader.Next();
  ASSERT_TRUE(r4 && std::holds_alternative<StereoRecord>(*r4));
  const auto& st = std::get<StereoRecord>(*r4);
  EXPECT_EQ(st.path, "stereo/000000.png");
  EXPECT_EQ(st.disparity.data, Pattern(8, 4).data);
  EXPECT_FALSE(reader.Next().has_value());
  EXPECT_EQ(reader.skipped_count(), 0);
}

struct MalformedCase {
  const char* name;
  const char* bad_line;
  const char* message;
};

// A log whose log.tsv is `body`, with one good 8x4 PNG at stereo/ok.png.
class MalformedLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteText(dir_ / "sensors.yaml", SensorConfigToYaml(SmallSensors()));
    std::filesystem::create_directory(dir_ / "stereo");
    WriteDisparityPng(dir_ / "stereo/ok.png", Pattern(8, 4));
  }
  // Reads the whole log; returns the error message ("" when it read through).
  std::string ReadAll(const std::string& body, int* error_line = nullptr) {
    WriteText(dir_ / "log.tsv", body);
    try {
      LogReader reader(dir_.path());
      while (reader.Next()) {
      }
    } catch (const InputError& e) {
      if (error_line) *error_line = e.line();
      EXPECT_EQ(e.file(), dir_ / "log.tsv");
      return e.what();
    }
    return "";
  }
  // Each case's bad line as line 3 of a log, between two good records: its message, there.
  template <size_t N>
  void ExpectEachBad(const MalformedCase (&cases)[N]) {
    for (const MalformedCase& c : cases) {
      SCOPED_TRACE(c.name);
      int line = 0;
      const std::string body =
          std::string("# header\nODOM 0.1 0 0 0\n") + c.bad_line + "\nODOM 0.9 0 0 0\n";
      const std::string what = ReadAll(body, &line);
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_EQ(line, 3) << what;
    }
  }
  TempDir dir_;
};

TEST_F(MalformedLogTest, EachBadRecordGivesItsDocumentedError) {
  const MalformedCase cases[] = {
      {"truncated line", "ODOM 0.5 1.0 2.0", "truncated record"},
      {"extra fields", "TRUTH 0.5 1 2 3 4", "extra fields"},
      {"wrong beam count", "LASER 0.5 4 1 2 3 4", "wrong beam count 4: sensors.yaml says 3"},
      {"too few ranges", "LASER 0.5 3 1 2", "truncated record"},
      {"not a number", "ODOM 0.5 1.0 abc 0.1", "y 'abc' is not a number"},
      {"time not a number", "ODOM 0.5x 1.0 2.0 0.1", "time '0.5x' is not a number"},
      {"inf pose", "TRUTH 0.5 1.0 inf 0.1", "y 'inf' is not finite"},
      {"missing PNG", "STEREO 0.5 stereo/none.png", "cannot open the disparity image"},
      {"path escapes", "STEREO 0.5 ../outside.png", "leaves the log directory"},
      {"absolute path", "STEREO 0.5 /etc/passwd", "leaves the log directory"},
      {"unknown type", "SONAR 0.5 1 2 3", "unknown record type 'SONAR'"},
  };
  ExpectEachBad(cases);
}

TEST_F(MalformedLogTest, WrongPngSizeDepthOrChannelsAreErrors) {
  cv::imwrite(dir_ / "stereo/big.png", cv::Mat(5, 9, CV_16UC1, cv::Scalar(100)));
  cv::imwrite(dir_ / "stereo/eight.png", cv::Mat(4, 8, CV_8UC1, cv::Scalar(100)));
  cv::imwrite(dir_ / "stereo/rgb.png", cv::Mat(4, 8, CV_16UC3, cv::Scalar(1, 2, 3)));
  WriteText(dir_ / "stereo/junk.png", "this is not a png");
  EXPECT_NE(ReadAll("STEREO 0.1 stereo/big.png\n").find("expected 8x4 pixels"), std::string::npos);
  EXPECT_NE(ReadAll("STEREO 0.1 stereo/eight.png\n").find("got 8-bit"), std::string::npos);
  EXPECT_NE(ReadAll("STEREO 0.1 stereo/rgb.png\n").find("3 channel(s)"), std::string::npos);
  EXPECT_NE(ReadAll("STEREO 0.1 stereo/junk.png\n").find("not a PNG"), std::string::npos);
  EXPECT_EQ(ReadAll("STEREO 0.1 stereo/ok.png\n"), "");
}

GrayImage Gray(int w, int h, int seed) {
  GrayImage g{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h)};
  for (size_t i = 0; i < g.data.size(); ++i) g.data[i] = static_cast<uint8_t>(i * 37 + seed);
  return g;
}

SensorConfig PairSensors() {
  SensorConfig s = SmallSensors();
  s.stereo.input = StereoInput::kImages;
  return s;
}

// A log of image pairs (sensors.yaml: stereo input images): the writer puts each pair's two
// 8-bit PNGs beside a STEREO_PAIR line; the reader gives them back exactly, and hands them to
// the matcher hook, whose disparity the record then carries.
TEST(LogIoTest, ImagePairsRoundTripAndGoThroughTheMatcherHook) {
  TempDir dir;
  {
    LogWriter w(dir.path(), PairSensors());
    StereoRecord pair(0.05, "");
    pair.lower = Gray(16, 8, 1);  // twice the 8 x 4 panorama
    pair.upper = Gray(16, 8, 2);
    w.Write(pair);
    w.Close();
  }
  EXPECT_EQ(LogReader(dir.path()).sensors().stereo.input, StereoInput::kImages);
  {
    LogReader reader(dir.path());
    const auto r = reader.Next();
    ASSERT_TRUE(r && std::holds_alternative<StereoRecord>(*r));
    const auto& st = std::get<StereoRecord>(*r);
    EXPECT_TRUE(st.is_pair());
    EXPECT_EQ(st.path, "stereo/000000_lower.png");
    EXPECT_EQ(st.upper_path, "stereo/000000_upper.png");
    EXPECT_EQ(st.lower.data, Gray(16, 8, 1).data);
    EXPECT_EQ(st.upper.data, Gray(16, 8, 2).data);
    EXPECT_TRUE(st.disparity.data.empty());
  }
  ReadOptions hooked;
  int calls = 0;
  hooked.match_pairs = [&](const StereoConfig& config, StereoRecord* st) {
    ++calls;
    EXPECT_EQ(config.width, 8);
    st->disparity = Pattern(8, 4);
  };
  LogReader reader(dir.path(), hooked);
  const auto r = reader.Next();
  ASSERT_TRUE(r);
  EXPECT_EQ(std::get<StereoRecord>(*r).disparity.data, Pattern(8, 4).data);
  EXPECT_EQ(calls, 1);
  // convert copies the pairs to a log v1 (the matcher hook is not used) and refuses a bag.
  TempDir out;
  EXPECT_EQ(ConvertLog(dir.path(), hooked, out / "copy", false).records, 1);
  EXPECT_EQ(calls, 1);
  const auto copied = LogReader(out / "copy").Next();
  ASSERT_TRUE(copied);
  EXPECT_EQ(std::get<StereoRecord>(*copied).upper.data, Gray(16, 8, 2).data);
  EXPECT_THROW(ConvertLog(dir.path(), hooked, out / "pairs.bag", false), InputError);
  EXPECT_FALSE(std::filesystem::exists(out / "pairs.bag"));
}

TEST_F(MalformedLogTest, BadImagePairsGiveOneClearMessage) {
  WriteText(dir_ / "sensors.yaml", SensorConfigToYaml(PairSensors()));
  WriteGrayPng(dir_ / "stereo/a.png", Gray(16, 8, 1));
  WriteGrayPng(dir_ / "stereo/b.png", Gray(16, 8, 2));
  WriteGrayPng(dir_ / "stereo/small.png", Gray(8, 8, 3));
  WriteGrayPng(dir_ / "stereo/odd.png", Gray(12, 6, 3));
  WriteGrayPng(dir_ / "stereo/scale3.png", Gray(24, 12, 3));
  cv::imwrite(dir_ / "stereo/deep.png", cv::Mat(8, 16, CV_16UC1, cv::Scalar(100)));
  WriteText(dir_ / "stereo/junk.png", "this is not a png");
  std::string png;
  {
    std::ifstream in(dir_ / "stereo/b.png", std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(in), {});
  }
  WriteText(dir_ / "stereo/cut.png", png.substr(0, png.size() / 2));
  const MalformedCase cases[] = {
      {"sizes differ", "STEREO_PAIR 0.5 stereo/a.png stereo/scale3.png", "differ in size: 16x8"},
      {"not a multiple", "STEREO_PAIR 0.5 stereo/odd.png stereo/odd.png",
       "not a whole multiple of the 8x4 panorama"},
      {"not a multiple either", "STEREO_PAIR 0.5 stereo/small.png stereo/small.png",
       "not a whole multiple"},
      {"missing image", "STEREO_PAIR 0.5 stereo/a.png stereo/none.png", "cannot open the image"},
      {"16-bit", "STEREO_PAIR 0.5 stereo/deep.png stereo/b.png",
       "expected an 8-bit single-channel PNG, got 16-bit"},
      {"not a PNG", "STEREO_PAIR 0.5 stereo/a.png stereo/junk.png", "not a PNG"},
      {"corrupt PNG", "STEREO_PAIR 0.5 stereo/a.png stereo/cut.png", "stereo/cut.png"},
      {"one path", "STEREO_PAIR 0.5 stereo/a.png", "truncated record"},
      {"path escapes", "STEREO_PAIR 0.5 stereo/a.png ../b.png", "leaves the log directory"},
      {"a disparity record", "STEREO 0.5 stereo/ok.png", "sensors.yaml's stereo input is images"},
  };
  ExpectEachBad(cases);
  EXPECT_EQ(ReadAll("STEREO_PAIR 0.5 stereo/a.png stereo/b.png\n"), "");
  // A disparity log refuses pairs.
  WriteText(dir_ / "sensors.yaml", SensorConfigToYaml(SmallSensors()));
  EXPECT_NE(ReadAll("STEREO_PAIR 0.5 stereo/a.png stereo/b.png\n")
                .find("sensors.yaml's stereo input is disparity"),
            std::string::npos);
}

TEST_F(MalformedLogTest, NanAndInfRangesAreNoReturnNotErrors) {
  EXPECT_EQ(ReadAll("LASER 0.1 3 nan inf -1\n"), "");
  LogReader reader(dir_.path());
  const auto r = reader.Next();
  ASSERT_TRUE(r.has_value());
  const auto& scan = std::get<LaserRecord>(*r);
  for (double range : scan.ranges_m) EXPECT_FALSE(reader.sensors().lrf.IsReturn(range));
}

TEST_F(MalformedLogTest, SkipBadCountsAndGoesOn) {
  WriteText(dir_ / "log.tsv",
            "ODOM 0.1 0 0 0\nODOM 0.2 0 0\nLASER 0.3 2 1 2\nODOM 0.4 1 1 1\nODOM 0.5 0 0 x\n");
  ReadOptions options;
  options.skip_bad = true;
  LogReader reader(dir_.path(), options);
  int good = 0;
  while (reader.Next()) ++good;
  EXPECT_EQ(good, 2);
  EXPECT_EQ(reader.skipped_count(), 3);
  ASSERT_EQ(reader.skipped().size(), 3u);
  EXPECT_EQ(reader.skipped()[0].line, 2);
  EXPECT_EQ(reader.skipped()[2].line, 5);
}

TEST_F(MalformedLogTest, MissingSensorsYamlOrLogTsvIsAnIoError) {
  std::filesystem::remove(dir_ / "sensors.yaml");
  WriteText(dir_ / "log.tsv", "ODOM 0 0 0 0\n");
  EXPECT_THROW(LogReader{dir_.path()}, IoError);
  EXPECT_THROW(OpenLog(dir_ / "nothing-here"), IoError);
}

TEST_F(MalformedLogTest, AnOverlongLineIsRejectedWithoutReadingItIntoMemory) {
  std::string body = "ODOM 0.1 0 0 0\nLASER 0.2 3";
  body.append(3 << 20, '1');  // 3 MiB of digits on one line
  body += "\nODOM 0.3 0 0 0\n";
  int line = 0;
  const std::string what = ReadAll(body, &line);
  EXPECT_NE(what.find("longer than 1 MiB"), std::string::npos) << what;
  EXPECT_EQ(line, 2);
}

TEST_F(MalformedLogTest, AnEmptyLogAndAnHoursLongGapReadThrough) {
  // Documented behaviour: an empty log.tsv is a log with no records (commands that need
  // records say so); a gap of hours is no error (clocks: log_clock_test).
  EXPECT_EQ(ReadAll(""), "");
  EXPECT_EQ(ReadAll("ODOM 0.1 0 0 0\nODOM 7200.1 1 0 0\nLASER 7200.2 3 1 2 3\n"), "");
  LogReader reader(dir_.path());
  ASSERT_TRUE(reader.Next().has_value());
  const auto r = reader.Next();
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(RecordTime(*r), 7200.1);
}

TEST_F(MalformedLogTest, ATwoGigabyteLineStreamsThroughWithoutBeingHeld) {
  // log.tsv is a FIFO fed 2 GiB of digits on one line: the reader skips the line while it
  // streams past (memory stays at its 1 MiB cap) and goes on with the next record.
  const std::string fifo = dir_ / "log.tsv";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([fifo] {
    FILE* f = std::fopen(fifo.c_str(), "w");
    if (!f) return;
    std::fputs("ODOM 0.1 0 0 0\nLASER 0.2 3 ", f);
    const std::string chunk(1 << 20, '1');
    for (int i = 0; i < 2048; ++i) std::fwrite(chunk.data(), 1, chunk.size(), f);
    std::fputs("\nODOM 0.3 0 0 0\n", f);
    std::fclose(f);
  });
  ReadOptions options;
  options.skip_bad = true;
  LogReader reader(dir_.path(), options);
  int good = 0;
  while (reader.Next()) ++good;
  writer.join();
  EXPECT_EQ(good, 2);
  ASSERT_EQ(reader.skipped_count(), 1);
  EXPECT_EQ(reader.skipped()[0].line, 2);
  EXPECT_NE(reader.skipped()[0].reason.find("longer than 1 MiB"), std::string::npos);
}

}  // namespace
}  // namespace omninav::io
