#include "omninav/mapping/sensor_health.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace omninav::mapping {
namespace {

TEST(AnalyzeStreamTest, FindsGapsCountsTheMissingAndIgnoresThemForThePeriod) {
  std::vector<double> t;
  for (int k = 0; k < 100; ++k) {
    if ((k >= 20 && k < 25) || k == 60 || k == 61) continue;  // 5 and 2 scans missing
    t.push_back(0.1 * k);
  }
  const StreamTiming s = AnalyzeStream(t);
  EXPECT_EQ(s.records, 93);
  EXPECT_NEAR(s.median_period_s, 0.1, 1e-9);
  EXPECT_EQ(s.gaps, 2);
  EXPECT_EQ(s.missing_records, 7);
  EXPECT_NEAR(s.longest_gap_s, 0.6, 1e-9);
  EXPECT_LT(s.stamp_jitter_s, 1e-9);
}

TEST(AnalyzeStreamTest, EstimatesTheJitterOfSingleStamps) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> e(0.0, 0.008);
  std::vector<double> t;
  for (int k = 0; k < 2000; ++k) t.push_back(0.1 * k + e(rng));
  const StreamTiming s = AnalyzeStream(t);
  EXPECT_NEAR(s.stamp_jitter_s, 0.008, 0.0008);
  EXPECT_NEAR(s.median_period_s, 0.1, 0.001);
  EXPECT_EQ(s.gaps, 0);
}

TEST(AnalyzeStreamTest, TooFewRecordsSayNothing) {
  const StreamTiming s = AnalyzeStream({0.0, 5.0});
  EXPECT_EQ(s.records, 2);
  EXPECT_EQ(s.gaps, 0);
  EXPECT_EQ(s.median_period_s, 0.0);
}

// Straight along x at 0.4 m/s for 60 s; odometry follows the truth except that from 20 s
// to 30 s the left wheel is stuck (track 0.5 m): half the distance and a turn.
TEST(CheckOdometryTest, FindsTheStretchWhereAWheelStuck) {
  Trajectory truth, odometry;
  std::vector<double> times;
  Pose2 odom;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    truth.Add(t, Pose2(0.4 * t, 0.0, 0.0));
    if (k > 0) {
      const bool stuck = t > 20.0 + 1e-9 && t <= 30.0 + 1e-9;
      odom = odom * (stuck ? Pose2(0.02, 0.0, 0.04 / 0.5) : Pose2(0.04, 0.0, 0.0));
    }
    odometry.Add(t, odom);
    times.push_back(t);
  }
  const OdometryCheck c = CheckOdometry(odometry, truth, times);
  EXPECT_EQ(c.steps, 60);
  ASSERT_EQ(c.intervals.size(), 1u);
  EXPECT_NEAR(c.intervals[0].first, 20.0, 1.0 + 1e-9);
  EXPECT_NEAR(c.intervals[0].second, 30.0, 1.0 + 1e-9);
  EXPECT_EQ(c.disagreeing, 10);
  EXPECT_NEAR(c.max_heading_error_rad, 0.8, 1e-6);  // 1 s of stuck wheel
  // The same odometry against itself: nothing.
  const OdometryCheck self = CheckOdometry(odometry, odometry, times);
  EXPECT_EQ(self.disagreeing, 0);
  EXPECT_TRUE(self.intervals.empty());
}

}  // namespace
}  // namespace omninav::mapping
