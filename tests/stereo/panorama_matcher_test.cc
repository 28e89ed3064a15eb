// The real matcher on rendered panoramas (issue 16): a textured wall's disparity is found to
// a fraction of a pixel, a uniform one is refused rather than matched on the cameras' noise
// (and is matched wrongly when the texture check is off), a repetitive one gets the wrong
// matches it is there for, bad pairs are refused.

#include "omninav/stereo/panorama_matcher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "omninav/core/errors.h"
#include "omninav/sim/panorama_renderer.h"

namespace omninav::stereo {
namespace {

using sim::SurfaceKind;

// A wall 3 m ahead of the robot (x = 3), 8 m wide, 2.5 m tall; the robot at the origin.
sim::World Wall(bool textured, bool repetitive) {
  sim::World world;
  sim::WorldObject wall;
  wall.center = {3.05, 0.0};
  wall.size = {0.1, 8.0};
  wall.z_max_m = 2.5;
  wall.textured = textured;
  wall.repetitive = repetitive;
  world.objects.push_back(wall);
  return world;
}

struct WallFigures {
  long pixels = 0, valid = 0, off = 0;
  double median_error = 0.0;
};

// The matched panorama against the truth, over the pixels that see the wall.
WallFigures MatchWall(bool textured, const StereoMatcherOptions& matcher, bool repetitive = false) {
  const sim::World world = Wall(textured, repetitive);
  const sim::RayCaster caster(world);
  const StereoConfig config;
  ImageOptions images;
  sim::PanoramaRenderer renderer(caster, config, images, 1);
  const sim::PanoramaPair pair = renderer.Render(Pose2());
  const StereoConfig fine = sim::PanoramaRenderer::Scaled(config, images.scale);
  const cv::Mat d =
      MatchImagePair(pair.lower, pair.upper, fine.min_disparity_px, fine.max_disparity_px, matcher);
  const DisparityImage panorama = ToPanorama(d, config, images.scale, matcher);
  WallFigures f;
  std::vector<double> errors;
  const SurfaceKind wall = !textured    ? SurfaceKind::kUntextured
                           : repetitive ? SurfaceKind::kRepetitive
                                        : SurfaceKind::kTextured;
  for (int r = 0; r < config.height; ++r) {
    for (int c = 0; c < config.width; ++c) {
      if (static_cast<SurfaceKind>(pair.kind.at<uint8_t>(r, c)) != wall) continue;
      ++f.pixels;
      if (panorama.at(r, c) == 0) continue;
      ++f.valid;
      const double e = std::fabs(panorama.at(r, c) / config.disparity_scale -
                                 pair.truth_disparity.at<float>(r, c));
      f.off += e > 1.0;
      errors.push_back(e);
    }
  }
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    f.median_error = errors[errors.size() / 2];
  }
  return f;
}

TEST(PanoramaMatcherTest, ATexturedWallIsMatchedToAFractionOfAPixel) {
  const WallFigures f = MatchWall(true, StereoMatcherOptions{});
  std::printf("textured wall: %ld pixels, %ld valid, %ld off by > 1 px, median error %.3f px\n",
              f.pixels, f.valid, f.off, f.median_error);
  ASSERT_GT(f.pixels, 1000);
  EXPECT_GT(f.valid, 0.7 * f.pixels);
  EXPECT_LT(f.off, 0.03 * f.valid);
  EXPECT_LT(f.median_error, 0.3);
}

TEST(PanoramaMatcherTest, AUniformWallIsRefusedNotMatchedOnTheNoise) {
  const WallFigures f = MatchWall(false, StereoMatcherOptions{});
  StereoMatcherOptions unchecked;
  unchecked.min_texture = 0.0;
  const WallFigures g = MatchWall(false, unchecked);
  std::printf(
      "uniform wall: %ld of %ld pixels matched (%ld off by > 1 px); without the texture "
      "check %ld (%ld off)\n",
      f.valid, f.pixels, f.off, g.valid, g.off);
  ASSERT_GT(f.pixels, 1000);
  EXPECT_LT(f.valid, 0.1 * f.pixels);
  EXPECT_GT(g.off, 0.2 * g.pixels);  // the check is what refuses them
}

// `texture: repetitive` does what it is for: stripes that repeat along the epipolar lines
// invite wrong matches that the matcher's checks do not catch (SGBM's smoothness makes them
// consistent), where the noise texture gives none. The mapper must survive them (issue 16).
TEST(PanoramaMatcherTest, ARepetitiveWallInvitesWrongMatches) {
  const WallFigures plain = MatchWall(true, StereoMatcherOptions{});
  const WallFigures f = MatchWall(true, StereoMatcherOptions{}, true);
  StereoMatcherOptions unchecked;
  unchecked.uniqueness_ratio = 0;
  unchecked.disp12_max_diff = -1;
  const WallFigures g = MatchWall(true, unchecked, true);
  std::printf(
      "repetitive wall: %ld of %ld pixels matched, %ld off by > 1 px (noise texture: "
      "%ld); without the uniqueness and left-right checks %ld matched, %ld off\n",
      f.valid, f.pixels, f.off, plain.off, g.valid, g.off);
  ASSERT_GT(f.pixels, 1000);
  EXPECT_GT(f.off, 0.03 * f.pixels);
  EXPECT_LT(plain.off, 0.1 * f.off);
  EXPECT_LT(f.valid, plain.valid);  // the checks refuse part of them
}

// A table top 1 m deep, 4 cm thick at 0.72 m, its near edge at x = near_x, this wide.
sim::WorldObject TableTop(double near_x, double width_m) {
  sim::WorldObject top;
  top.center = {near_x + 0.5, 0.0};
  top.size = {1.0, width_m};
  top.z_min_m = 0.68;
  top.z_max_m = 0.72;
  return top;
}

// The truth's surface kinds tell a table top seen from above from its front face and from
// walls, so that the matcher can be judged where it fails (stereo_eval's "tops").
TEST(PanoramaMatcherTest, ATableTopSeenFromAboveIsATop) {
  sim::World world;
  const sim::WorldObject top = TableTop(1.5, 1.2);
  world.objects.push_back(top);
  const sim::RayCaster caster(world);
  const StereoConfig config;
  ASSERT_GT(config.mount.z, top.z_max_m);
  sim::PanoramaRenderer renderer(caster, config, ImageOptions{}, 1);
  const sim::PanoramaPair pair = renderer.Render(Pose2());
  long tops = 0;
  for (int r = 0; r < config.height; ++r) {
    const auto kind = static_cast<SurfaceKind>(pair.kind.at<uint8_t>(r, 0));  // straight ahead
    if (kind == SurfaceKind::kTop) {
      ++tops;
      // Its range lies on the top, beyond the near edge (x = 1.5).
      EXPECT_GT(config.focal_px * config.baseline_m / pair.truth_disparity.at<float>(r, 0), 1.5);
    }
  }
  EXPECT_GE(tops, 2);  // the top spans a few rows from the robot's 2 m
}

// A table top 2-3 m ahead seen from the cameras above it, a textured wall behind: its
// disparity changes about a pixel per row, which SGBM's blocks take for the wall's; the
// sweep of horizontal planes finds it. The top's pixels, those matched within 1 px, and
// those matched more than 1 px too far (free space claimed through the top).
struct TopFigures {
  long tops = 0, right = 0, too_far = 0;
};
TopFigures MatchTop(const StereoMatcherOptions& matcher) {
  sim::World world = Wall(true, false);
  world.objects[0].center = {4.05, 0.0};
  world.objects.push_back(TableTop(2.0, 3.0));
  const sim::RayCaster caster(world);
  const StereoConfig config;
  const ImageOptions images;
  sim::PanoramaRenderer renderer(caster, config, images, 1);
  const sim::PanoramaPair pair = renderer.Render(Pose2());
  const DisparityImage d = MatchScaledPair(pair.lower, pair.upper, config, images.scale, matcher);
  TopFigures f;
  for (int r = 0; r < config.height; ++r) {
    for (int c = 0; c < config.width; ++c) {
      if (static_cast<SurfaceKind>(pair.kind.at<uint8_t>(r, c)) != SurfaceKind::kTop) continue;
      ++f.tops;
      if (d.at(r, c) == 0) continue;
      const double error =
          d.at(r, c) / config.disparity_scale - pair.truth_disparity.at<float>(r, c);
      f.right += std::fabs(error) <= 1.0;
      f.too_far += error < -1.0;
    }
  }
  EXPECT_GT(f.tops, 50);
  return f;
}

TEST(PanoramaMatcherTest, ThePlaneSweepFindsATableTopTheBlockMatcherMisses) {
  StereoMatcherOptions matcher;
  const TopFigures with = MatchTop(matcher);
  matcher.plane_sweep = false;
  const TopFigures without = MatchTop(matcher);
  const double share = static_cast<double>(with.right) / with.tops;
  const double alone = static_cast<double>(without.right) / without.tops;
  std::printf("table top matched within 1 px: %.1f%% with the plane sweep, %.1f%% without\n",
              100.0 * share, 100.0 * alone);
  // Rendered with a ray per pixel the sweep found 65.6%: averaged over the pixel's area the
  // top is blurred over two or three times as much of it in the lower view as in the upper
  // one, which a row shift does not undo (28.2%; SGBM alone 0.6%).
  EXPECT_GT(share, 0.2);
  EXPECT_GT(share, alone + 0.2);
}

// Where SGBM cannot match the top it fills it with the wall's disparity behind: lines of
// sight that would show the table free. The sweep's checks drop those answers (their own
// window disagrees with the upper image, or a nearer plane explains them as well).
TEST(PanoramaMatcherTest, TheSweepDropsTheMatchersAnswersThroughATableTop) {
  StereoMatcherOptions matcher;
  const TopFigures checked = MatchTop(matcher);
  matcher.sweep_min_match_ncc = -1.0;
  matcher.sweep_veto_margin = -1.0;
  const TopFigures unchecked = MatchTop(matcher);
  std::printf("table top pixels matched > 1 px too far: %ld of %ld checked, %ld unchecked\n",
              checked.too_far, checked.tops, unchecked.too_far);
  EXPECT_LT(checked.too_far, 0.5 * unchecked.too_far);
  EXPECT_GT(checked.right, 0.8 * unchecked.right);  // the top's own matches stay
}

TEST(PanoramaMatcherTest, APairOfDifferentSizesIsRefused) {
  const cv::Mat a(100, 720, CV_8UC1, cv::Scalar(100)), b(100, 700, CV_8UC1, cv::Scalar(100));
  EXPECT_THROW(MatchImagePair(a, b, 2.0, 80.0, StereoMatcherOptions{}), InputError);
  const cv::Mat c(100, 720, CV_16UC1, cv::Scalar(100));
  EXPECT_THROW(MatchImagePair(a, c, 2.0, 80.0, StereoMatcherOptions{}), InputError);
}

}  // namespace
}  // namespace omninav::stereo

namespace omninav::stereo {
namespace {

// A pixel in the bottom rows looks at things whose match lies below the upper image (even
// the floor's, the farthest it can see, at B (r - v0) / H rows): MatchPair leaves them
// without a disparity instead of taking what the matcher found there. The paper's geometry
// (H 1 m, B 0.25 m, v0 24.5 of 50 rows): rows 45-49. Before a textured wall 1.5 m away
// (10 px of disparity: rows from 40 on cannot match it), rows 30-39 match, 45-49 do not.
TEST(PanoramaMatcherTest, RowsWhoseMatchIsOutOfTheUpperViewGetNone) {
  sim::World world = Wall(true, false);
  world.objects[0].center = {1.55, 0.0};
  const sim::RayCaster caster(world);
  const StereoConfig config;
  sim::PanoramaRenderer renderer(caster, config, ImageOptions{}, 1);
  const sim::PanoramaPair pair = renderer.Render(Pose2());
  auto gray = [](const cv::Mat& m) { return GrayImage{m.cols, m.rows, {m.datastart, m.dataend}}; };
  const DisparityImage d =
      MatchPair(gray(pair.lower), gray(pair.upper), config, StereoMatcherOptions{});
  long above = 0, bottom = 0;
  for (int c = -20; c <= 20; ++c) {  // the columns facing the wall
    const int col = (c + config.width) % config.width;
    for (int r = 30; r < 40; ++r) above += d.at(r, col) != 0;
    for (int r = 45; r < config.height; ++r) bottom += d.at(r, col) != 0;
  }
  EXPECT_GT(above, 41 * 10 * 7 / 10);
  EXPECT_EQ(bottom, 0);
  EXPECT_THROW(MatchPair(GrayImage{10, 4, std::vector<uint8_t>(40)}, gray(pair.upper), config,
                         StereoMatcherOptions{}),
               InputError);
}

}  // namespace
}  // namespace omninav::stereo
