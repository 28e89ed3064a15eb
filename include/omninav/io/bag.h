#pragma once

#include <memory>
#include <string>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/io/record_source.h"

namespace omninav::io {

// Whether `path` names a ROS 1 bag (by its extension, ".bag").
bool IsBagPath(const std::string& path);
// Whether this build reads and writes bags (ROS 1's rosbag_storage was found).
bool BagSupport();

// Reads a ROS 1 bag with rosbag's C++ API (no roscore) as a stream of records, in one pass:
// the topics of ReadOptions::bag - sensor_msgs/LaserScan, stereo_msgs/DisparityImage or a
// sensor_msgs/Image of disparities (16UC1 in log v1's PNG units, 32FC1 in pixels),
// nav_msgs/Odometry, and /tf's truth transform - each record at its header stamp. Messages
// are put in stamp order within a window of ClockOptions::backwards_tolerance_s (a bag
// stores them as they arrived); one older than what was already given out by at most
// that window is held at its time, by more it is a bad record. The sensors come from
// ReadOptions::sensors_path or sensors.yaml beside the bag, the mounts from /tf_static
// when it has them. Throws IoError when the bag cannot be opened or is corrupt and
// InputError for a missing topic, a topic of the wrong type or a bad message (naming the
// bag, the topic and the message's index in the bag).
std::unique_ptr<RecordSource> OpenBag(const std::string& path, const ReadOptions& options);

// Writes every record of `source` as a bag at `path` (atomically: whole or not at all),
// with the message types above (disparity as stereo_msgs/DisparityImage, 32FC1), the
// sensors' mounting on /tf_static and truth on /tf; sensors.yaml is written beside it.
// Returns the number of messages written.
long WriteBag(RecordSource& source, const RosOptions& bag, const std::string& path);

}  // namespace omninav::io
