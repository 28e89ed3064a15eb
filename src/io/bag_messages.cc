#include "bag_messages.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

namespace omninav::io {
namespace {

double Yaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion YawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

bool Finite(const geometry_msgs::Quaternion& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w) &&
         q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w > 1e-12;
}

template <typename T>
bool Fail(std::string* why, const T& what) {
  std::ostringstream s;
  s << what;
  *why = s.str();
  return false;
}

// Checks an image's geometry against the panorama: size, and rows of `bytes` per pixel.
bool CheckImage(const sensor_msgs::Image& image, const StereoConfig& stereo, size_t bytes,
                std::string* why) {
  if (static_cast<int>(image.width) != stereo.width ||
      static_cast<int>(image.height) != stereo.height) {
    return Fail(why, "disparity image " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + ", sensors.yaml says " +
                         std::to_string(stereo.width) + "x" + std::to_string(stereo.height));
  }
  if (image.is_bigendian) return Fail(why, "big-endian image data is not supported");
  if (image.step < image.width * bytes ||
      image.data.size() < static_cast<size_t>(image.step) * image.height) {
    return Fail(why, "image data shorter than its " + std::to_string(image.height) + " rows of " +
                         std::to_string(image.step) + " bytes");
  }
  return true;
}

// A 32FC1 image of disparities in pixels into PNG units; below `min_px` or not finite: none.
void FromPixels(const sensor_msgs::Image& image, double min_px, double scale, DisparityImage* out) {
  *out = DisparityImage(static_cast<int>(image.width), static_cast<int>(image.height));
  for (int r = 0; r < out->height; ++r) {
    const uint8_t* row = image.data.data() + static_cast<size_t>(r) * image.step;
    for (int c = 0; c < out->width; ++c) {
      float d;
      std::memcpy(&d, row + 4 * c, sizeof(d));
      if (!std::isfinite(d) || d <= 0.0f || d < min_px) continue;
      out->at(r, c) = static_cast<uint16_t>(std::clamp(std::lround(d * scale), 0L, 65535L));
    }
  }
}

// A float32 range as the decimal it was most likely written from: the shortest decimal that
// rounds to it, read as a double. A log's 2.4583 m comes back as 2.4583, not as
// 2.45829999446868896...; a range a driver computed in float32 keeps its value.
double ShortestDecimal(float v) {
  if (!std::isfinite(v)) return v;
  char buf[32];
  const auto written = std::to_chars(buf, buf + sizeof(buf), v);
  double d = v;
  std::from_chars(buf, written.ptr, d);
  return d;
}

}  // namespace

std::string FrameName(const std::string& frame_id) {
  return !frame_id.empty() && frame_id[0] == '/' ? frame_id.substr(1) : frame_id;
}

Mount MountOf(const geometry_msgs::Transform& t) {
  return Mount{t.translation.x, t.translation.y, t.translation.z, Yaw(t.rotation)};
}

bool DecodeScan(const sensor_msgs::LaserScan& scan, const LrfConfig& lrf, LaserRecord* out,
                std::string* why) {
  if (static_cast<int>(scan.ranges.size()) != lrf.beams) {
    return Fail(why, std::to_string(scan.ranges.size()) + " ranges, sensors.yaml says " +
                         std::to_string(lrf.beams) + " beams");
  }
  if (!(std::fabs(scan.angle_min - lrf.angle_min_rad) <= 1e-4) ||
      !(std::fabs(scan.angle_increment - lrf.angle_increment_rad) <= 1e-5)) {
    std::ostringstream s;
    s << "angle_min " << scan.angle_min << " rad, increment " << scan.angle_increment
      << " rad; sensors.yaml says " << lrf.angle_min_rad << " and " << lrf.angle_increment_rad;
    return Fail(why, s.str());
  }
  out->ranges_m.resize(scan.ranges.size());
  std::transform(scan.ranges.begin(), scan.ranges.end(), out->ranges_m.begin(), ShortestDecimal);
  return true;
}

bool DecodeOdometry(const nav_msgs::Odometry& odom, OdomRecord* out, std::string* why) {
  const geometry_msgs::Pose& p = odom.pose.pose;
  if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !Finite(p.orientation)) {
    return Fail(why, "pose not finite");
  }
  out->odom_T_robot = Pose2(p.position.x, p.position.y, Yaw(p.orientation));
  return true;
}

bool DecodeTransform(const geometry_msgs::Transform& t, Pose2* out, std::string* why) {
  if (!std::isfinite(t.translation.x) || !std::isfinite(t.translation.y) || !Finite(t.rotation)) {
    return Fail(why, "transform not finite");
  }
  *out = Pose2(t.translation.x, t.translation.y, Yaw(t.rotation));
  return true;
}

bool DecodeDisparity(const stereo_msgs::DisparityImage& d, const StereoConfig& stereo,
                     DisparityImage* out, std::string* why) {
  if (d.image.encoding != "32FC1") {
    return Fail(why, "disparity encoding '" + d.image.encoding + "', expected 32FC1");
  }
  if (!CheckImage(d.image, stereo, 4, why)) return false;
  FromPixels(d.image, std::isfinite(d.min_disparity) ? d.min_disparity : 0.0,
             stereo.disparity_scale, out);
  return true;
}

bool DecodeDisparityImage(const sensor_msgs::Image& image, const StereoConfig& stereo,
                          DisparityImage* out, std::string* why) {
  if (image.encoding == "32FC1") {
    if (!CheckImage(image, stereo, 4, why)) return false;
    FromPixels(image, 0.0, stereo.disparity_scale, out);
    return true;
  }
  if (image.encoding != "16UC1" && image.encoding != "mono16") {
    return Fail(why, "disparity encoding '" + image.encoding + "', expected 16UC1 or 32FC1");
  }
  if (!CheckImage(image, stereo, 2, why)) return false;
  *out = DisparityImage(static_cast<int>(image.width), static_cast<int>(image.height));
  for (int r = 0; r < out->height; ++r) {
    std::memcpy(&out->data[static_cast<size_t>(r) * out->width],
                image.data.data() + static_cast<size_t>(r) * image.step, 2 * out->width);
  }
  return true;
}

sensor_msgs::LaserScan EncodeScan(const LaserRecord& r, const LrfConfig& lrf,
                                  const std::string& frame) {
  sensor_msgs::LaserScan scan;
  scan.header.frame_id = frame;
  scan.angle_min = static_cast<float>(lrf.angle_min_rad);
  scan.angle_increment = static_cast<float>(lrf.angle_increment_rad);
  scan.angle_max = static_cast<float>(lrf.BeamBearing(lrf.beams - 1));
  scan.range_min = 0.0f;
  scan.range_max = static_cast<float>(lrf.range_max_m);
  scan.ranges.assign(r.ranges_m.begin(), r.ranges_m.end());
  return scan;
}

nav_msgs::Odometry EncodeOdometry(const OdomRecord& r, const std::string& odom_frame,
                                  const std::string& base_frame) {
  nav_msgs::Odometry odom;
  odom.header.frame_id = odom_frame;
  odom.child_frame_id = base_frame;
  odom.pose.pose = EncodePose(r.odom_T_robot);
  return odom;
}

geometry_msgs::Transform EncodeTransform(const Pose2& pose, double z) {
  geometry_msgs::Transform t;
  t.translation.x = pose.x;
  t.translation.y = pose.y;
  t.translation.z = z;
  t.rotation = YawQuaternion(pose.theta);
  return t;
}

geometry_msgs::TransformStamped EncodeTransformStamped(const Pose2& pose, double z, double time_s,
                                                       const std::string& parent,
                                                       const std::string& child) {
  geometry_msgs::TransformStamped s;
  s.header.stamp = ros::Time(time_s);
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform = EncodeTransform(pose, z);
  return s;
}

geometry_msgs::Pose EncodePose(const Pose2& pose) {
  geometry_msgs::Pose p;
  p.position.x = pose.x;
  p.position.y = pose.y;
  p.orientation = YawQuaternion(pose.theta);
  return p;
}

stereo_msgs::DisparityImage EncodeDisparity(const StereoRecord& r, const StereoConfig& stereo,
                                            const std::string& frame) {
  stereo_msgs::DisparityImage d;
  d.header.frame_id = frame;
  d.image.header = d.header;
  d.image.width = static_cast<uint32_t>(r.disparity.width);
  d.image.height = static_cast<uint32_t>(r.disparity.height);
  d.image.encoding = "32FC1";
  d.image.step = 4 * d.image.width;
  d.image.data.resize(static_cast<size_t>(d.image.step) * d.image.height);
  for (size_t i = 0; i < r.disparity.data.size(); ++i) {
    const uint16_t v = r.disparity.data[i];
    const float px = v ? static_cast<float>(v / stereo.disparity_scale) : -1.0f;  // -1: none
    std::memcpy(&d.image.data[4 * i], &px, sizeof(px));
  }
  d.f = static_cast<float>(stereo.focal_px);
  d.T = static_cast<float>(stereo.baseline_m);
  d.min_disparity = 0.0f;
  d.max_disparity = static_cast<float>(stereo.max_disparity_px);
  d.delta_d = static_cast<float>(1.0 / stereo.disparity_scale);
  d.valid_window.width = d.image.width;
  d.valid_window.height = d.image.height;
  return d;
}

}  // namespace omninav::io
