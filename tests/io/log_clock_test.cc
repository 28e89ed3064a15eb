// Clocks of real logs (docs/formats.md "Clocks"): the record order is the truth, the stamps
// are evidence. Fixtures are written here from the bundled sample's scans as a Carmen log,
// clean and with each broken-clock pattern seen in public logs.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"
#include "omninav/egomotion/evaluation.h"
#include "omninav/io/carmen_reader.h"
#include "omninav/io/log_reader.h"
#include "omninav/io/log_summary.h"

namespace omninav::io {
namespace {

using omninav::testing::SourcePath;
using omninav::testing::TempDir;
using omninav::testing::WriteText;

// One Carmen record whose time stamp a test may rewrite.
struct FixtureLine {
  bool scan = false;
  std::string head;  // "FLASER n r... x y th ox oy oth" or "ODOM x y th tv rv acc"
  double time_s = 0.0;
  std::string stamp;  // as written: "%.6f" of time_s unless a test says otherwise
};

// The first `scans` scans of data/sample with its odometry, as FLASER and ODOM records;
// each scan's pose fields carry the truth (a corrected log's reference).
std::vector<FixtureLine> SampleAsCarmen(int scans) {
  ReadOptions lrf_only;
  lrf_only.load_images = false;
  LogReader sample(SourcePath("data/sample"), lrf_only);
  std::vector<FixtureLine> lines;
  Pose2 truth;
  char buf[128];
  while (auto r = sample.Next()) {
    if (const auto* t = std::get_if<TruthRecord>(&*r)) truth = t->world_T_robot;
    if (const auto* o = std::get_if<OdomRecord>(&*r)) {
      std::snprintf(buf, sizeof(buf), "ODOM %.6f %.6f %.6f 0 0 0", o->odom_T_robot.x,
                    o->odom_T_robot.y, o->odom_T_robot.theta);
      lines.push_back({false, buf, o->time_s, ""});
    }
    if (const auto* l = std::get_if<LaserRecord>(&*r)) {
      if (scans-- == 0) break;
      std::string head = "FLASER " + std::to_string(l->ranges_m.size());
      for (double range : l->ranges_m) {
        std::snprintf(buf, sizeof(buf), " %.4f", range);
        head += buf;
      }
      std::snprintf(buf, sizeof(buf), " %.6f %.6f %.6f 0 0 0", truth.x, truth.y, truth.theta);
      lines.push_back({true, head + buf, l->time_s, ""});
    }
  }
  for (FixtureLine& line : lines) {
    std::snprintf(buf, sizeof(buf), "%.6f", line.time_s);
    line.stamp = buf;
  }
  return lines;
}

std::string CarmenText(const std::vector<FixtureLine>& lines) {
  std::string text = "# written by log_clock_test\n";
  for (const FixtureLine& l : lines) text += l.head + " " + l.stamp + " host " + l.stamp + "\n";
  return text;
}

struct ReadBack {
  std::vector<Record> records;
  LogSummary summary;
  std::vector<Pose2> estimate;  // the accumulated ego-motion estimate at each scan
};

ReadBack ReadCarmen(const TempDir& dir, const std::vector<FixtureLine>& lines) {
  const std::string path = dir / "log.clf";
  WriteText(path, CarmenText(lines));
  ReadBack out;
  {
    CarmenReader reader(path);
    while (auto r = reader.Next()) out.records.push_back(*r);
  }
  {
    CarmenReader reader(path);
    out.summary = SummarizeLog(reader);
  }
  CarmenReader reader(path);
  std::filesystem::create_directories(dir / "ego");
  egomotion::EvaluationTrajectories trajectories;
  egomotion::EvaluateLog(reader, egomotion::EstimatorOptions{}, dir / "ego", {}, false,
                         &trajectories);
  for (const auto& p : trajectories.estimate.poses()) out.estimate.push_back(p.pose);
  return out;
}

std::string ClockOf(const ReadBack& r, const std::string& stream) {
  for (const StreamSummary& s : r.summary.streams) {
    if (s.type == stream) return s.clock;
  }
  return "";
}

// Reads the fixture clean and as `mutate` breaks it; checks that both give the same records
// in the same order, times that never go backwards, and the same ego-motion estimate.
class CarmenClockTest : public ::testing::Test {
 protected:
  void SetUp() override {
    clean_lines_ = SampleAsCarmen(60);
    clean_ = ReadCarmen(dir_, clean_lines_);
    ASSERT_EQ(clean_.estimate.size(), 59u);  // one per scan pair
  }
  ReadBack Broken(const std::function<void(std::vector<FixtureLine>*)>& mutate) {
    std::vector<FixtureLine> lines = clean_lines_;
    mutate(&lines);
    ReadBack broken = ReadCarmen(dir_, lines);
    EXPECT_EQ(broken.records.size(), clean_.records.size());
    for (size_t i = 0; i < std::min(broken.records.size(), clean_.records.size()); ++i) {
      EXPECT_EQ(broken.records[i].index(), clean_.records[i].index()) << "record " << i;
      if (i > 0) {
        EXPECT_GE(RecordTime(broken.records[i]), RecordTime(broken.records[i - 1]));
      }
    }
    EXPECT_EQ(broken.estimate.size(), clean_.estimate.size());
    for (size_t i = 0; i < std::min(broken.estimate.size(), clean_.estimate.size()); ++i) {
      EXPECT_EQ(broken.estimate[i].x, clean_.estimate[i].x) << "scan " << i;
      EXPECT_EQ(broken.estimate[i].y, clean_.estimate[i].y) << "scan " << i;
      EXPECT_EQ(broken.estimate[i].theta, clean_.estimate[i].theta) << "scan " << i;
    }
    return broken;
  }
  double TimeOfRecord(const ReadBack& r, size_t i) const { return RecordTime(r.records[i]); }

  TempDir dir_;
  std::vector<FixtureLine> clean_lines_;
  ReadBack clean_;
};

TEST_F(CarmenClockTest, TheCleanFixtureIsInOrderWithItsOwnStamps) {
  EXPECT_EQ(ClockOf(clean_, "LASER"), "in order");
  EXPECT_EQ(ClockOf(clean_, "ODOM"), "in order");
  EXPECT_NEAR(clean_.summary.streams[1].first_time_s, 0.0, 1e-12);
  EXPECT_NEAR(clean_.summary.streams[1].last_time_s, 5.9, 1e-9);
}

TEST_F(CarmenClockTest, OdometryAFewMillisecondsOutOfOrderIsKeptInFileOrder) {
  int broken = 0;
  const ReadBack r = Broken([&](std::vector<FixtureLine>* lines) {
    // Every 10th ODOM goes 6 ms before the record written before it.
    int odom = 0;
    for (size_t i = 1; i < lines->size(); ++i) {
      FixtureLine& l = (*lines)[i];
      if (l.scan || ++odom % 10 != 0) continue;
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.6f", (*lines)[i - 1].time_s - 0.006);
      l.stamp = buf;
      ++broken;
    }
  });
  ASSERT_GT(broken, 20);
  EXPECT_EQ(ClockOf(r, "ODOM"),
            std::to_string(broken) + " stamps out of order by at most 6 ms, kept in file order");
  EXPECT_EQ(ClockOf(r, "LASER"), "in order");
}

TEST_F(CarmenClockTest, ADenormalStampIsReplacedFromItsNeighbours) {
  size_t scan_index = 0;
  const ReadBack r = Broken([&](std::vector<FixtureLine>* lines) {
    int scans = 0, odoms = 0;
    for (size_t i = 0; i < lines->size(); ++i) {
      FixtureLine& l = (*lines)[i];
      if (l.scan && ++scans == 30) l.stamp = "7.42699e-313", scan_index = i;
      if (!l.scan && ++odoms == 100) l.stamp = "5.45506e-312";
    }
  });
  EXPECT_EQ(ClockOf(r, "LASER"),
            "1 stamp unusable (1 denormal); replaced from the neighbouring stamps of the stream");
  EXPECT_EQ(ClockOf(r, "ODOM"),
            "1 stamp unusable (1 denormal); replaced from the neighbouring stamps of the stream");
  // The 30th scan sits halfway between the 29th and 31st: at 2.9 s. Its record index: the
  // fixture line's, plus one TRUTH record per scan before and at it.
  EXPECT_NEAR(TimeOfRecord(r, scan_index + 30), 2.9, 1e-9);
}

TEST_F(CarmenClockTest, ACountdownThenAWrappedClockIsRebuiltFromRecordOrder) {
  long negative[2] = {0, 0}, wrapped[2] = {0, 0};  // ODOM, LASER
  const ReadBack r = Broken([&](std::vector<FixtureLine>* lines) {
    for (size_t i = 0; i < lines->size(); ++i) {
      // 0, -0.042, -0.084, ... then a 32-bit counter's wrap printed as a double.
      const double stamp = i < 20 ? -0.042 * double(i) : 4294970000.0;
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%g", stamp);
      (*lines)[i].stamp = buf;
      const int stream = (*lines)[i].scan ? 1 : 0;
      if (i > 0 && i < 20) ++negative[stream];
      if (i >= 20) ++wrapped[stream];
    }
  });
  ASSERT_EQ(negative[1] + wrapped[1], 60);  // every scan's stamp (line 0 is an ODOM at 0)
  EXPECT_EQ(ClockOf(r, "LASER"),
            "60 stamps unusable (" + std::to_string(negative[1]) + " negative, " +
                std::to_string(wrapped[1]) +
                " wrapped at 2^32 s); times rebuilt at 5 Hz from record order");
  EXPECT_EQ(ClockOf(r, "ODOM"),
            std::to_string(negative[0] + wrapped[0]) + " stamps unusable (" +
                std::to_string(negative[0]) + " negative, " + std::to_string(wrapped[0]) +
                " wrapped at 2^32 s); times from record order between LASER records");
  EXPECT_NEAR(r.summary.streams[1].rate_hz(), 5.0, 1e-9);
}

TEST_F(CarmenClockTest, EqualStampsEverywhereAreRebuiltAtTheNominalRate) {
  const ReadBack r = Broken([](std::vector<FixtureLine>* lines) {
    for (FixtureLine& l : *lines) l.stamp = "1018930000.000000";
  });
  EXPECT_EQ(ClockOf(r, "LASER"),
            "all 60 LASER stamps equal; times rebuilt at 5 Hz from record order");
  EXPECT_EQ(ClockOf(r, "ODOM"),
            "all 301 ODOM stamps equal; times from record order between LASER records");
  const StreamSummary& laser = r.summary.streams[1];
  EXPECT_NEAR(laser.first_time_s, 1018930000.0, 1e-6);
  EXPECT_NEAR(laser.last_time_s - laser.first_time_s, 59 / 5.0, 1e-6);
}

TEST_F(CarmenClockTest, AnOdometryClockOffTheScansIsPlacedByRecordOrder) {
  const ReadBack r = Broken([](std::vector<FixtureLine>* lines) {
    for (FixtureLine& l : *lines) {
      if (l.scan) continue;
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.6f", l.time_s + 3600.0);  // another host, an hour off
      l.stamp = buf;
    }
  });
  EXPECT_EQ(ClockOf(r, "ODOM").rfind("clock off LASER's by up to 3.6e+03 s; times from record "
                                     "order between LASER records",
                                     0),
            0u)
      << ClockOf(r, "ODOM");
}

TEST(LogClockTest, LogV1SmallStepsAreHeldAndUnusableStampsRepaired) {
  TempDir dir;
  WriteText(dir / "sensors.yaml",
            omninav::testing::ReadText(SourcePath("data/sample/sensors.yaml")));
  WriteText(dir / "log.tsv",
            "ODOM 0.1 0 0 0\nODOM 0.05 1 0 0\nODOM nan 2 0 0\nODOM 0.3 3 0 0\nODOM 1e-320 4 0 0\n"
            "ODOM 0.5 5 0 0\n");
  LogReader reader(dir.path());
  std::vector<double> times;
  while (auto r = reader.Next()) times.push_back(RecordTime(*r));
  ASSERT_EQ(times.size(), 6u);
  EXPECT_DOUBLE_EQ(times[1], 0.1);      // held at the record before
  EXPECT_NEAR(times[2], 0.175, 1e-12);  // between 0.05 and 0.3 (its neighbours' stamps)
  EXPECT_NEAR(times[4], 0.4, 1e-12);
  ASSERT_EQ(reader.clocks().size(), 1u);
  EXPECT_EQ(reader.clocks()[0].Describe(),
            "2 stamps unusable (1 not finite, 1 denormal); replaced from the neighbouring stamps "
            "of the stream; 1 stamp out of order by at most 50 ms, kept in file order");
}

TEST(LogClockTest, AFifoIsReadOnceWithTheStreamingRules) {
  TempDir dir;
  WriteText(dir / "sensors.yaml",
            omninav::testing::ReadText(SourcePath("data/sample/sensors.yaml")));
  const std::string fifo = dir / "log.tsv";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([fifo] {
    FILE* f = std::fopen(fifo.c_str(), "w");
    if (!f) return;
    std::fputs("ODOM 1.0 0 0 0\nODOM 0.95 0 0 0\nODOM nan 0 0 0\nODOM 0.5 0 0 0\nODOM 1.1 0 0 0\n",
               f);
    std::fclose(f);
  });
  ReadOptions options;
  options.skip_bad = true;
  LogReader reader(dir.path(), options);
  std::vector<double> times;
  while (auto r = reader.Next()) times.push_back(RecordTime(*r));
  writer.join();
  EXPECT_EQ(times, (std::vector<double>{1.0, 1.0, 1.1}));
  ASSERT_EQ(reader.skipped().size(), 2u);
  EXPECT_NE(reader.skipped()[0].reason.find("time nan is unusable"), std::string::npos);
  EXPECT_NE(reader.skipped()[1].reason.find("goes backwards by 500 ms (more than the tolerance"),
            std::string::npos);
}

TEST(LogClockTest, ErrorMessagesEscapeWhatIsNotPrintable) {
  TempDir dir;
  WriteText(dir / "sensors.yaml",
            omninav::testing::ReadText(SourcePath("data/sample/sensors.yaml")));
  WriteText(dir / "log.tsv", std::string("ODOM 0.1 0 0 0\nOD\x01M\xff\x1b[2J 0.2 0 0 0\n"));
  LogReader reader(dir.path());
  try {
    while (reader.Next()) {
    }
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown record type 'OD\\x01M\\xff\\x1b[2J'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(EscapeForMessage("caf\xc3\xa9 \x7f"), "caf\xc3\xa9 \\x7f");  // UTF-8 stays
}

}  // namespace
}  // namespace omninav::io
