#include "omninav/core/trajectory_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

namespace omninav {
namespace {

// A curvy reference: 60 poses along an arc that tightens, heading along the path.
std::vector<Pose2> CurvyReference() {
  std::vector<Pose2> poses;
  Pose2 p(0.5, -1.0, 0.2);
  for (int i = 0; i < 60; ++i) {
    poses.push_back(p);
    p = p * Pose2(0.2, 0.0, 0.01 * i);
  }
  return poses;
}

std::vector<Pose2> Transformed(const Pose2& a_T_b, const std::vector<Pose2>& poses) {
  std::vector<Pose2> out;
  for (const Pose2& p : poses) out.push_back(a_T_b * p);
  return out;
}

TEST(TrajectoryMetricsTest, AteOfARotatedAndShiftedCopyIsZero) {
  const std::vector<Pose2> reference = CurvyReference();
  const Pose2 other_T_world(3.0, -2.0, 2.7);
  const auto ate = ComputeAte(Transformed(other_T_world, reference), reference);
  ASSERT_TRUE(ate);
  EXPECT_EQ(ate->count, 60);
  EXPECT_NEAR(ate->rmse_m, 0.0, 1e-9);
  // The alignment found undoes the transform.
  const Pose2 world_T_other = other_T_world.inverse();
  EXPECT_NEAR(ate->reference_T_estimate.x, world_T_other.x, 1e-9);
  EXPECT_NEAR(ate->reference_T_estimate.y, world_T_other.y, 1e-9);
  EXPECT_NEAR(NormalizeAngle(ate->reference_T_estimate.theta - world_T_other.theta), 0.0, 1e-9);
}

TEST(TrajectoryMetricsTest, AteOfAKnownPerturbationIsItsRmsAfterAlignment) {
  // A 2 m square; the corners pushed by 0.1 m along x in alternate directions. The push has
  // zero mean and no moment about the centroid, so the best alignment leaves it whole: every
  // corner is 0.1 m off, ATE = 0.1 m, whatever rigid transform the estimate comes in.
  const std::vector<Pose2> reference = {
      {0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {2.0, 2.0, 0.0}, {0.0, 2.0, 0.0}};
  std::vector<Pose2> perturbed = reference;
  for (size_t i = 0; i < perturbed.size(); ++i) perturbed[i].x += i % 2 == 0 ? 0.1 : -0.1;
  const auto ate = ComputeAte(Transformed(Pose2(-4.0, 1.5, -1.2), perturbed), reference);
  ASSERT_TRUE(ate);
  EXPECT_NEAR(ate->rmse_m, 0.1, 1e-12);

  // No scale is fitted: the square 10% too large about its centre is off by 0.1 x sqrt(2) m
  // at every corner.
  std::vector<Pose2> scaled = reference;
  for (Pose2& p : scaled) {
    p.x = 1.0 + 1.1 * (p.x - 1.0);
    p.y = 1.0 + 1.1 * (p.y - 1.0);
  }
  EXPECT_NEAR(ComputeAte(Transformed(Pose2(0.3, 0.2, 0.5), scaled), reference)->rmse_m,
              0.1 * std::sqrt(2.0), 1e-12);
}

TEST(TrajectoryMetricsTest, AteOfNothingIsAMiss) {
  EXPECT_FALSE(ComputeAte(std::vector<Pose2>{}, std::vector<Pose2>{}));
}

TEST(TrajectoryMetricsTest, RpeOverOneMetreOfAHeadingBiasPerMetre) {
  // The reference drives straight along x in steps of 0.125 m (exact in binary, so that 8
  // steps are exactly 1 m); the estimate turns by b = 0.02 rad per metre as it drives:
  // each step is 0.125 m ahead, then a turn of beta = 0.125 b.
  constexpr double kStep = 0.125, kBias = 0.02, kBeta = kStep * kBias;
  std::vector<Pose2> reference, estimate;
  Pose2 est;
  for (int i = 0; i <= 160; ++i) {  // 20 m
    reference.emplace_back(i * kStep, 0.0, 0.0);
    estimate.push_back(est);
    est = est * Pose2(kStep, 0.0, kBeta);
  }
  // Over 1 m (8 steps) the estimate moves by kStep * sum_{k<8} e^{i k beta} (a geometric
  // sum) and turns by 8 beta = b; the reference moves by (1, 0). The error, seen from the
  // reference motion, is that displacement minus (1, 0), for every one of the 161 - 8 pairs.
  const std::complex<double> w = std::polar(1.0, kBeta);
  const std::complex<double> moved = kStep * (1.0 - std::pow(w, 8)) / (1.0 - w);
  const double expected_m = std::abs(moved - 1.0);
  EXPECT_NEAR(expected_m, 0.00875, 2e-5);  // about 0.125 * 28 * beta sideways

  const auto rpe = ComputeRpe(estimate, reference, 1.0);
  ASSERT_TRUE(rpe);
  EXPECT_EQ(rpe->count, 153);
  EXPECT_NEAR(rpe->mean_translation_m, expected_m, 1e-12);
  EXPECT_NEAR(rpe->mean_rotation_rad, kBias * 1.0, 1e-12);

  // Over 10 m: 80 steps, 10 b, 81 pairs.
  const auto rpe10 = ComputeRpe(estimate, reference, 10.0);
  ASSERT_TRUE(rpe10);
  EXPECT_EQ(rpe10->count, 81);
  EXPECT_NEAR(rpe10->mean_rotation_rad, kBias * 10.0, 1e-12);
  EXPECT_NEAR(rpe10->mean_translation_m,
              std::abs(kStep * (1.0 - std::pow(w, 80)) / (1.0 - w) - 10.0), 1e-12);
}

TEST(TrajectoryMetricsTest, RpeIgnoresEitherWorldFrameAndMissesWhenThePathIsTooShort) {
  const std::vector<Pose2> reference = CurvyReference();  // 59 steps of 0.2 m: 11.8 m
  const auto rpe = ComputeRpe(Transformed(Pose2(7.0, 1.0, -0.4), reference), reference, 0.9);
  ASSERT_TRUE(rpe);
  EXPECT_EQ(rpe->count, 55);  // 5 steps of 0.2 m pass 0.9 m: pairs (i, i + 5)
  EXPECT_NEAR(rpe->mean_translation_m, 0.0, 1e-9);
  EXPECT_NEAR(rpe->mean_rotation_rad, 0.0, 1e-9);
  EXPECT_FALSE(ComputeRpe(reference, reference, 12.0));
}

}  // namespace
}  // namespace omninav
