#pragma once

#include <opencv2/core.hpp>

#include "omninav/core/options.h"
#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"

namespace omninav::stereo {

// Disparity from a panoramic image pair with a real matcher (issue 16): OpenCV's StereoSGBM
// (or StereoBM) along the vertical epipolar lines. The images (lower = the reference
// viewpoint, upper = a baseline above it; CV_8UC1, `scale` times the configuration's
// resolution) are turned a quarter so that a column becomes a row running upwards, where a
// point of disparity d in the lower image lies d pixels to the left in the upper one:
// OpenCV's left-right convention. The rows are padded by the search range so that the whole
// panorama is searched. The matcher's left-right check, uniqueness ratio and speckle filter
// are on (StereoMatcherOptions). Returns the disparity at the images' resolution (CV_32FC1,
// their pixels, 1/16 px steps; 0: no match).
cv::Mat MatchImagePair(const cv::Mat& lower, const cv::Mat& upper, double min_disparity_px,
                       double max_disparity_px, const StereoMatcherOptions& options);

// The matcher's disparity taken to the panorama of `config` (a log's disparity image): the
// median of each scale x scale block's matches, divided by the scale, when at least
// min_valid_share of the block matched and the disparity is within the configuration's
// range; quantised by disparity_scale.
DisparityImage ToPanorama(const cv::Mat& disparity, const StereoConfig& config, int scale,
                          const StereoMatcherOptions& options);

// The images of a pair (`scale` times the panorama of `config`) to the panorama:
// MatchImagePair over the scaled search range, the plane sweep when on, the rows out of the
// upper view dropped, then ToPanorama.
DisparityImage MatchScaledPair(const cv::Mat& lower, const cv::Mat& upper,
                               const StereoConfig& config, int scale,
                               const StereoMatcherOptions& options);

// A log's STEREO_PAIR images (lower = the reference viewpoint; both `scale` times the
// panorama of `config` in each direction, the reader has checked) matched and taken to the
// panorama (MatchScaledPair).
DisparityImage MatchPair(const GrayImage& lower, const GrayImage& upper, const StereoConfig& config,
                         const StereoMatcherOptions& options);

}  // namespace omninav::stereo
