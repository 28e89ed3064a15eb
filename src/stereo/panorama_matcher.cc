#include "omninav/stereo/panorama_matcher.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "omninav/core/errors.h"

namespace omninav::stereo {
namespace {

// A panorama turned a quarter clockwise: row r, column c go to row c, column (rows - 1 - r),
// then padded on the left by `pad` columns of the image's mean grey (nothing to match).
cv::Mat Turned(const cv::Mat& image, int pad) {
  cv::Mat turned;
  cv::rotate(image, turned, cv::ROTATE_90_CLOCKWISE);
  cv::Mat padded;
  cv::copyMakeBorder(turned, padded, 0, 0, pad, 0, cv::BORDER_CONSTANT,
                     cv::Scalar(cv::mean(image)[0]));
  return padded;
}

// The standard deviation of the image over each pixel's block (CV_32FC1).
cv::Mat LocalDeviation(const cv::Mat& image, int block) {
  cv::Mat f, mean, mean2;
  image.convertTo(f, CV_32F);
  const cv::Size size(block, block);
  cv::blur(f, mean, size, cv::Point(-1, -1), cv::BORDER_REFLECT);
  cv::blur(f.mul(f), mean2, size, cv::Point(-1, -1), cv::BORDER_REFLECT);
  const cv::Mat variance = cv::max(mean2 - mean.mul(mean), 0.0);
  cv::Mat deviation;
  cv::sqrt(variance, deviation);
  return deviation;
}

cv::Ptr<cv::StereoMatcher> MakeMatcher(int min_disparity, int disparities,
                                       const StereoMatcherOptions& o) {
  if (o.kind == MatcherKind::kBm) {
    cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(disparities, std::max(5, o.block_size | 1));
    bm->setMinDisparity(min_disparity);
    bm->setUniquenessRatio(o.uniqueness_ratio);
    bm->setSpeckleWindowSize(o.speckle_window);
    bm->setSpeckleRange(o.speckle_range);
    bm->setDisp12MaxDiff(o.disp12_max_diff);
    return bm;
  }
  const int area = o.block_size * o.block_size;  // OpenCV's suggested smoothness penalties
  return cv::StereoSGBM::create(min_disparity, disparities, o.block_size, 8 * area, 32 * area,
                                o.disp12_max_diff, 0, o.uniqueness_ratio, o.speckle_window,
                                o.speckle_range, cv::StereoSGBM::MODE_SGBM);
}

// A point seen in lower-image row r lies d rows lower in the upper image (d its disparity),
// and nothing a pixel below the horizon sees is farther than the floor, so its disparity is
// at least the floor's, B (r - v0) / H. Where even that puts the match below the upper
// image's last row, the pixel's match is out of the upper camera's view: whatever the
// matcher found there is wrong (the bottom rows: 45-49 of the paper's 50 at H = 1 m,
// B = 0.25 m).
void DropUnmatchableRows(const StereoConfig& config, int scale, cv::Mat* disparity) {
  const double v0 = (config.v0_px + 0.5) * scale - 0.5;  // the images' (PanoramaRenderer::Scaled)
  const double last = disparity->rows - 1;
  for (int r = 0; r < disparity->rows; ++r) {
    if (r <= v0 || r + config.baseline_m * (r - v0) / config.mount.z <= last) continue;
    disparity->row(r).setTo(0.0f);
  }
}

}  // namespace

cv::Mat MatchImagePair(const cv::Mat& lower, const cv::Mat& upper, double min_disparity_px,
                       double max_disparity_px, const StereoMatcherOptions& options) {
  if (lower.size() != upper.size() || lower.type() != CV_8UC1 || upper.type() != CV_8UC1) {
    throw InputError("stereo pair", "the two images differ in size or are not 8-bit grey");
  }
  const int min_d = std::max(0, static_cast<int>(std::floor(min_disparity_px)));
  const int span = static_cast<int>(std::ceil(max_disparity_px)) - min_d + 1;
  const int disparities = (span + 15) / 16 * 16;  // OpenCV: a multiple of 16
  const int pad = min_d + disparities;
  cv::Mat fixed;  // CV_16S, 16 x disparity
  MakeMatcher(min_d, disparities, options)->compute(Turned(lower, pad), Turned(upper, pad), fixed);
  cv::Mat turned = fixed(cv::Rect(pad, 0, fixed.cols - pad, fixed.rows));
  cv::Mat back;
  cv::rotate(turned, back, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Mat texture = LocalDeviation(lower, options.block_size);
  cv::Mat disparity(back.size(), CV_32FC1);
  for (int r = 0; r < back.rows; ++r) {
    for (int c = 0; c < back.cols; ++c) {
      const int16_t v = back.at<int16_t>(r, c);  // at or below min_d * 16: no match
      const bool textured = texture.at<float>(r, c) >= options.min_texture;
      disparity.at<float>(r, c) = v > min_d * 16 && textured ? v / 16.0f : 0.0f;
    }
  }
  return disparity;
}

DisparityImage ToPanorama(const cv::Mat& disparity, const StereoConfig& config, int scale,
                          const StereoMatcherOptions& options) {
  DisparityImage out(config.width, config.height);
  std::vector<float> block;
  for (int row = 0; row < config.height; ++row) {
    for (int col = 0; col < config.width; ++col) {
      block.clear();
      for (int r = row * scale; r < (row + 1) * scale && r < disparity.rows; ++r) {
        for (int c = col * scale; c < (col + 1) * scale && c < disparity.cols; ++c) {
          const float d = disparity.at<float>(r, c);
          if (d > 0.0f) block.push_back(d);
        }
      }
      if (block.empty() || block.size() < options.min_valid_share * scale * scale) continue;
      std::nth_element(block.begin(), block.begin() + block.size() / 2, block.end());
      const double d = block[block.size() / 2] / scale;
      if (d < config.min_disparity_px || d > config.max_disparity_px) continue;
      out.at(row, col) =
          static_cast<uint16_t>(std::clamp(std::lround(d * config.disparity_scale), 1L, 65535L));
    }
  }
  return out;
}

DisparityImage MatchPair(const GrayImage& lower, const GrayImage& upper, const StereoConfig& config,
                         const StereoMatcherOptions& options) {
  const int scale = config.width > 0 ? lower.width / config.width : 0;
  if (scale < 1 || lower.width != scale * config.width || lower.height != scale * config.height ||
      upper.width != lower.width || upper.height != lower.height) {
    throw InputError("stereo pair", "the images are not one whole multiple of the panorama");
  }
  auto mat = [](const GrayImage& g) {
    return cv::Mat(g.height, g.width, CV_8UC1, const_cast<uint8_t*>(g.data.data()));
  };
  cv::Mat disparity = MatchImagePair(mat(lower), mat(upper), config.min_disparity_px * scale,
                                     config.max_disparity_px * scale, options);
  DropUnmatchableRows(config, scale, &disparity);
  return ToPanorama(disparity, config, scale, options);
}

}  // namespace omninav::stereo
