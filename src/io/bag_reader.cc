// Reading ROS 1 bags (io/bag.h): rosbag_storage's Bag and View, one streaming pass in the
// bag's order, records put in stamp order within the clock's tolerance window.

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <stereo_msgs/DisparityImage.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "bag_messages.h"
#include "omninav/core/errors.h"
#include "omninav/io/bag.h"
#include "omninav/io/sensor_config_io.h"

namespace fs = std::filesystem;

namespace omninav::io {
namespace {

constexpr const char* kStreamNames[] = {"ODOM", "LASER", "STEREO", "TRUTH"};

// The sensors: the given sensors.yaml or the one beside the bag.
SensorConfig LoadBagSensors(const std::string& bag_path, const std::string& sensors_path) {
  const std::string path = sensors_path.empty()
                               ? (fs::path(bag_path).parent_path() / "sensors.yaml").string()
                               : sensors_path;
  std::error_code ec;
  if (!sensors_path.empty() && !fs::exists(path, ec)) {
    throw IoError(path, "no such sensors file (--sensors)");
  }
  if (!fs::exists(path, ec)) {
    throw InputError(bag_path, "no sensors.yaml beside the bag (" + path +
                                   "): give the sensors with --sensors FILE");
  }
  return LoadSensorConfig(path);
}

class BagReader : public RecordSource {
 public:
  BagReader(const std::string& path, const ReadOptions& options)
      : path_(path), options_(options), sensors_(LoadBagSensors(path, options.sensors_path)) {
    try {
      bag_.open(path, rosbag::bagmode::Read);
      CheckTopics();
      ReadMounts();
      std::vector<std::string> topics = {ros_options().scan_topic, ros_options().odom_topic,
                                         ros_options().tf_topic};
      if (sensors_.has_stereo) topics.push_back(ros_options().disparity_topic);
      view_ = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(topics), ros::Time(0, 0));
      it_ = view_->begin();
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      // rosbag's errors, and ros::Time's range errors on a damaged index.
      throw IoError(path, std::string("cannot read the bag: ") + e.what());
    }
    for (int i = 0; i < 4; ++i) clocks_[i].stream = kStreamNames[i];
  }

  const SensorConfig& sensors() const override { return sensors_; }
  std::string format() const override { return "ROS bag"; }
  const std::string& path() const override { return path_; }
  std::vector<TopicSummary> topics() const override { return topics_; }
  std::vector<StreamClock> clocks() const override {
    std::vector<StreamClock> out;
    for (const StreamClock& c : clocks_) {
      if (c.count > 0) out.push_back(c);
    }
    return out;
  }

  std::optional<Record> Next() override {
    // Read on until the earliest buffered record is older than the newest stamp by the
    // window (or the bag ends): later messages can no longer come before it.
    const double window = options_.clock.backwards_tolerance_s;
    while (!ended_ && (pending_.empty() || pending_.begin()->first.first > newest_ - window)) {
      ReadMessage();
    }
    if (pending_.empty()) return std::nullopt;
    Record record = std::move(pending_.begin()->second);
    pending_.erase(pending_.begin());
    Emit(&record);
    return record;
  }

 private:
  const RosOptions& ros_options() const { return options_.ros; }

  // Every configured topic is in the bag with its type; the bag's topics for `info`.
  void CheckTopics() {
    std::map<std::string, std::string> types;
    rosbag::View all(bag_, ros::Time(0, 0), ros::TIME_MAX);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
    for (const auto& [topic, type] : types) {
      rosbag::View one(bag_, rosbag::TopicQuery(topic), ros::Time(0, 0));
      TopicSummary t{topic, type, static_cast<long>(one.size()), 0.0};
      const double span = (one.getEndTime() - one.getBeginTime()).toSec();
      if (t.count >= 2 && span > 0.0) t.rate_hz = (t.count - 1) / span;
      topics_.push_back(t);
    }
    auto expect = [&](const std::string& topic, const std::vector<std::string>& allowed,
                      bool required) {
      auto it = types.find(topic);
      if (it == types.end()) {
        if (!required) return;
        std::string present;
        for (const auto& [name, type] : types) present += " " + name + " (" + type + ")";
        throw InputError(path_, "no topic " + topic + " in the bag; it has:" +
                                    (present.empty() ? std::string(" nothing") : present) +
                                    " (topics: the configuration's ros section)");
      }
      for (const std::string& a : allowed) {
        if (it->second == a) return;
      }
      std::string names;
      for (const std::string& a : allowed) names += (names.empty() ? "" : " or ") + a;
      throw InputError(path_, "topic " + topic + " is " + it->second + ", expected " + names);
    };
    expect(ros_options().scan_topic, {"sensor_msgs/LaserScan"}, true);
    expect(ros_options().odom_topic, {"nav_msgs/Odometry"}, false);
    expect(ros_options().tf_topic, {"tf2_msgs/TFMessage"}, false);
    expect(ros_options().tf_static_topic, {"tf2_msgs/TFMessage"}, false);
    expect(ros_options().disparity_topic, {"stereo_msgs/DisparityImage", "sensor_msgs/Image"},
           sensors_.has_stereo);
  }

  // The sensors' mounts from /tf_static, where it has base -> laser and base -> camera.
  void ReadMounts() {
    rosbag::View view(bag_, rosbag::TopicQuery(ros_options().tf_static_topic), ros::Time(0, 0));
    long index = 0;
    for (const rosbag::MessageInstance& m : view) {
      ++index;
      tf2_msgs::TFMessage::ConstPtr tf = Instantiate<tf2_msgs::TFMessage>(m, index);
      for (const geometry_msgs::TransformStamped& t : tf->transforms) {
        if (FrameName(t.header.frame_id) != ros_options().base_frame) continue;
        const std::string child = FrameName(t.child_frame_id);
        if (child == ros_options().laser_frame) sensors_.lrf.mount = MountOf(t.transform);
        if (child == ros_options().camera_frame) sensors_.stereo.mount = MountOf(t.transform);
      }
    }
  }

  template <typename M>
  typename M::ConstPtr Instantiate(const rosbag::MessageInstance& m, long index) {
    typename M::ConstPtr msg;
    try {
      msg = m.instantiate<M>();
    } catch (const std::exception& e) {
      Bad(m.getTopic(), index, std::string("cannot decode the message: ") + e.what());
    }
    if (!msg) Bad(m.getTopic(), index, "not a " + std::string(ros::message_traits::datatype<M>()));
    return msg;
  }

  [[noreturn]] void Bad(const std::string& topic, long index, const std::string& what) const {
    throw InputError(path_, "message " + std::to_string(index) + " on " + topic + ": " + what);
  }

  // Reads one message of the view into the pending records (or notes the end).
  void ReadMessage() {
    const long index = ++read_;
    try {
      if (it_ == view_->end()) {
        ended_ = true;
        return;
      }
      Decode(*it_, index);
      ++it_;
    } catch (const InputError& e) {
      if (!options_.skip_bad) throw;
      NoteSkipped(static_cast<int>(index), e.what());
      ++it_;
    } catch (const std::exception& e) {
      // rosbag's own errors, and what its decoding of a damaged chunk throws (ros::Time's
      // range errors among them): the bag is corrupt.
      throw IoError(path_, "corrupt at message " + std::to_string(index) + ": " + e.what());
    }
  }

  void Decode(const rosbag::MessageInstance& m, long index) {
    const std::string& topic = m.getTopic();
    auto add = [&](Record record, const ros::Time& stamp) {
      // An unset stamp (0) takes the bag's time, unless that is the bag's earliest (a record
      // at 0 s, which a bag stores at ros::TIME_MIN).
      const double t =
          !stamp.isZero() || m.getTime() <= ros::TIME_MIN ? stamp.toSec() : m.getTime().toSec();
      SetRecordTime(&record, t);
      newest_ = std::max(newest_, t);
      pending_.emplace(std::make_pair(t, index), std::move(record));
    };
    std::string why;
    if (topic == ros_options().scan_topic) {
      auto scan = Instantiate<sensor_msgs::LaserScan>(m, index);
      LaserRecord r;
      if (!DecodeScan(*scan, sensors_.lrf, &r, &why)) Bad(topic, index, why);
      add(std::move(r), scan->header.stamp);
    } else if (topic == ros_options().odom_topic) {
      auto odom = Instantiate<nav_msgs::Odometry>(m, index);
      OdomRecord r;
      if (!DecodeOdometry(*odom, &r, &why)) Bad(topic, index, why);
      add(r, odom->header.stamp);
    } else if (topic == ros_options().disparity_topic) {
      StereoRecord r;
      r.path = "bag:" + topic + "#" + std::to_string(index);
      ros::Time stamp;
      if (m.getDataType() == "stereo_msgs/DisparityImage") {
        auto d = Instantiate<stereo_msgs::DisparityImage>(m, index);
        if (!DecodeDisparity(*d, sensors_.stereo, &r.disparity, &why)) Bad(topic, index, why);
        stamp = d->header.stamp;
      } else {
        auto image = Instantiate<sensor_msgs::Image>(m, index);
        if (!DecodeDisparityImage(*image, sensors_.stereo, &r.disparity, &why)) {
          Bad(topic, index, why);
        }
        stamp = image->header.stamp;
      }
      if (!options_.load_images) r.disparity = DisparityImage();
      add(std::move(r), stamp);
    } else if (topic == ros_options().tf_topic) {
      auto tf = Instantiate<tf2_msgs::TFMessage>(m, index);
      for (const geometry_msgs::TransformStamped& t : tf->transforms) {
        if (FrameName(t.header.frame_id) != ros_options().truth_parent_frame ||
            FrameName(t.child_frame_id) != ros_options().truth_frame) {
          continue;
        }
        TruthRecord r;
        if (!DecodeTransform(t.transform, &r.world_T_robot, &why)) Bad(topic, index, why);
        add(r, t.header.stamp);
      }
    }
  }

  // Gives a record out: times never decrease; a record older than the last one given out
  // by at most the tolerance is held at its time, by more it is bad.
  void Emit(Record* record) {
    StreamClock& clock = clocks_[record->index()];
    ++clock.count;
    const double t = RecordTime(*record);
    if (t < last_) {
      const double back = last_ - t;
      if (back > options_.clock.backwards_tolerance_s) {
        std::ostringstream what;
        what << clock.stream << " stamp " << t << " s is " << back
             << " s before the record given out before it (tolerance "
             << options_.clock.backwards_tolerance_s << " s: input.clock.backwards_tolerance_s)";
        throw InputError(path_, what.str());
      }
      ++clock.held;
      clock.max_backwards_s = std::max(clock.max_backwards_s, back);
      clock.state = ClockState::kHeld;
      SetRecordTime(record, last_);
    }
    last_ = RecordTime(*record);
  }

  std::string path_;
  ReadOptions options_;
  SensorConfig sensors_;
  rosbag::Bag bag_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
  std::vector<TopicSummary> topics_;
  std::map<std::pair<double, long>, Record> pending_;  // by (stamp, index in the bag)
  StreamClock clocks_[4];
  double newest_ = -1e300;  // the newest stamp read
  double last_ = -1e300;    // the time of the last record given out
  long read_ = 0;
  bool ended_ = false;
};

}  // namespace

bool BagSupport() { return true; }

std::unique_ptr<RecordSource> OpenBag(const std::string& path, const ReadOptions& options) {
  return std::make_unique<BagReader>(path, options);
}

}  // namespace omninav::io
