// libFuzzer target: the bag reader's message decoding (src/io/bag_messages.h) - the checks
// of LaserScan, DisparityImage, disparity Image, Odometry and transforms against the
// sensors - on messages whose fields come from the input. (ROS's own deserialisation is
// rosbag's; this is what omninav does with what it returns.) The first byte picks the
// message; a decoding that says why it refuses is an answer, a crash is a finding.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "bag_messages.h"

namespace {

// Reads fixed-size values from the input, zeros when it runs out.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  template <typename T>
  T Take() {
    T v{};
    const size_t n = std::min(sizeof(T), size_ - pos_);
    std::memcpy(&v, data_ + pos_, n);
    pos_ += n;
    return v;
  }
  std::string Rest() {
    std::string s(reinterpret_cast<const char*>(data_ + pos_), size_ - pos_);
    pos_ = size_;
    return s;
  }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};

sensor_msgs::Image TakeImage(Bytes* in) {
  static const char* kEncodings[] = {"32FC1", "16UC1", "mono16", "8UC1", ""};
  sensor_msgs::Image image;
  image.width = in->Take<uint16_t>() % 512;
  image.height = in->Take<uint8_t>() % 128;
  image.step = in->Take<uint16_t>();
  image.is_bigendian = in->Take<uint8_t>() % 2;
  image.encoding = kEncodings[in->Take<uint8_t>() % 5];
  const std::string rest = in->Rest();
  image.data.assign(rest.begin(), rest.end());
  return image;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace omninav;
  Bytes in(data, size);
  SensorConfig sensors;
  // Small panoramas too, so that short inputs can be the right size.
  if (in.Take<uint8_t>() % 2) sensors.stereo.width = 8, sensors.stereo.height = 4;
  std::string why;
  switch (in.Take<uint8_t>() % 5) {
    case 0: {
      sensor_msgs::LaserScan scan;
      scan.angle_min = in.Take<float>();
      scan.angle_increment = in.Take<float>();
      const uint16_t n = in.Take<uint16_t>() % 1024;
      for (uint16_t i = 0; i < n; ++i) scan.ranges.push_back(in.Take<float>());
      LaserRecord r;
      io::DecodeScan(scan, sensors.lrf, &r, &why);
      break;
    }
    case 1: {
      stereo_msgs::DisparityImage d;
      d.min_disparity = in.Take<float>();
      d.image = TakeImage(&in);
      DisparityImage out;
      io::DecodeDisparity(d, sensors.stereo, &out, &why);
      break;
    }
    case 2: {
      DisparityImage out;
      io::DecodeDisparityImage(TakeImage(&in), sensors.stereo, &out, &why);
      break;
    }
    case 3: {
      nav_msgs::Odometry odom;
      odom.pose.pose.position.x = in.Take<double>();
      odom.pose.pose.position.y = in.Take<double>();
      odom.pose.pose.orientation.z = in.Take<double>();
      odom.pose.pose.orientation.w = in.Take<double>();
      OdomRecord r;
      io::DecodeOdometry(odom, &r, &why);
      break;
    }
    default: {
      geometry_msgs::Transform t;
      t.translation.x = in.Take<double>();
      t.translation.y = in.Take<double>();
      t.rotation.x = in.Take<double>();
      t.rotation.w = in.Take<double>();
      Pose2 p;
      io::DecodeTransform(t, &p, &why);
      io::MountOf(t);
      break;
    }
  }
  return 0;
}
