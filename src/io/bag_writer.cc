// Writing ROS 1 bags (io/bag.h) with rosbag_storage.

#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "bag_messages.h"
#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/bag.h"
#include "omninav/io/sensor_config_io.h"

namespace fs = std::filesystem;

namespace omninav::io {
namespace {

// A bag stores times from ros::TIME_MIN (1 ns) on; a record at 0 s goes there (its header
// keeps the stamp).
ros::Time BagTime(double t) { return std::max(ros::Time(t), ros::TIME_MIN); }

class BagWriter {
 public:
  BagWriter(const std::string& path, const SensorConfig& sensors, const RosOptions& names)
      : sensors_(sensors), names_(names) {
    bag_.open(path, rosbag::bagmode::Write);
    bag_.setCompression(rosbag::compression::LZ4);
  }
  void Close() { bag_.close(); }
  long written() const { return written_; }

  void Write(const Record& record) {
    const double t = RecordTime(record);
    if (!mounts_written_) WriteMounts(t);
    if (const auto* r = std::get_if<LaserRecord>(&record)) {
      sensor_msgs::LaserScan scan = EncodeScan(*r, sensors_.lrf, names_.laser_frame);
      scan.header.stamp = ros::Time(t);
      Put(names_.scan_topic, t, scan);
    } else if (const auto* r = std::get_if<OdomRecord>(&record)) {
      nav_msgs::Odometry odom = EncodeOdometry(*r, names_.odom_frame, names_.base_frame);
      odom.header.stamp = ros::Time(t);
      Put(names_.odom_topic, t, odom);
    } else if (const auto* r = std::get_if<StereoRecord>(&record)) {
      stereo_msgs::DisparityImage d = EncodeDisparity(*r, sensors_.stereo, names_.camera_frame);
      d.header.stamp = d.image.header.stamp = ros::Time(t);
      Put(names_.disparity_topic, t, d);
    } else if (const auto* r = std::get_if<TruthRecord>(&record)) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(EncodeTransformStamped(
          r->world_T_robot, 0.0, t, names_.truth_parent_frame, names_.truth_frame));
      Put(names_.tf_topic, t, tf);
    }
  }

 private:
  template <typename M>
  void Put(const std::string& topic, double t, const M& msg) {
    bag_.write(topic, BagTime(t), msg);
    ++written_;
  }

  void WriteMounts(double t) {
    tf2_msgs::TFMessage tf;
    const Mount& l = sensors_.lrf.mount;
    const Mount& c = sensors_.stereo.mount;
    tf.transforms.push_back(
        EncodeTransformStamped(l.planar(), l.z, t, names_.base_frame, names_.laser_frame));
    tf.transforms.push_back(
        EncodeTransformStamped(c.planar(), c.z, t, names_.base_frame, names_.camera_frame));
    Put(names_.tf_static_topic, t, tf);
    mounts_written_ = true;
  }

  SensorConfig sensors_;
  RosOptions names_;
  rosbag::Bag bag_;
  bool mounts_written_ = false;
  long written_ = 0;
};

}  // namespace

long WriteBag(RecordSource& source, const RosOptions& names, const std::string& path) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  long written = 0;
  try {
    BagWriter writer(tmp, source.sensors(), names);
    while (auto record = source.Next()) writer.Write(*record);
    writer.Close();
    written = writer.written();
    WriteBeside((fs::path(path).parent_path() / "sensors.yaml").string(),
                SensorConfigToYaml(source.sensors()),
                "a different sensors.yaml is already beside the bag; write it elsewhere");
  } catch (const rosbag::BagException& e) {
    std::remove(tmp.c_str());
    throw IoError(path, std::string("cannot write the bag: ") + e.what());
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw IoError(path, "cannot move the bag into place: " + ec.message());
  }
  return written;
}

}  // namespace omninav::io
