#pragma once

// Internal: ROS message <-> record conversions of the bag reader and writer (and the fuzz
// target of the reader's decoding). Each Decode* checks the message against the sensors and
// says what is wrong in `why`.

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <stereo_msgs/DisparityImage.h>

#include <string>

#include "omninav/core/records.h"
#include "omninav/core/sensor_config.h"

namespace omninav::io {

// A tf frame name without its leading '/'.
std::string FrameName(const std::string& frame_id);
// The planar part of a transform: x, y, z and the yaw of its rotation.
Mount MountOf(const geometry_msgs::Transform& t);

bool DecodeScan(const sensor_msgs::LaserScan& scan, const LrfConfig& lrf, LaserRecord* out,
                std::string* why);
bool DecodeOdometry(const nav_msgs::Odometry& odom, OdomRecord* out, std::string* why);
bool DecodeTransform(const geometry_msgs::Transform& t, Pose2* out, std::string* why);
// stereo_msgs/DisparityImage: a 32FC1 image in pixels; a value below min_disparity, or not
// finite, is no match.
bool DecodeDisparity(const stereo_msgs::DisparityImage& d, const StereoConfig& stereo,
                     DisparityImage* out, std::string* why);
// sensor_msgs/Image: 16UC1 (or mono16) in log v1's PNG units, 32FC1 in pixels.
bool DecodeDisparityImage(const sensor_msgs::Image& image, const StereoConfig& stereo,
                          DisparityImage* out, std::string* why);

sensor_msgs::LaserScan EncodeScan(const LaserRecord& r, const LrfConfig& lrf,
                                  const std::string& frame);
nav_msgs::Odometry EncodeOdometry(const OdomRecord& r, const std::string& odom_frame,
                                  const std::string& base_frame);
geometry_msgs::Transform EncodeTransform(const Pose2& pose, double z);
geometry_msgs::TransformStamped EncodeTransformStamped(const Pose2& pose, double z, double time_s,
                                                       const std::string& parent,
                                                       const std::string& child);
geometry_msgs::Pose EncodePose(const Pose2& pose);
stereo_msgs::DisparityImage EncodeDisparity(const StereoRecord& r, const StereoConfig& stereo,
                                            const std::string& frame);

}  // namespace omninav::io
