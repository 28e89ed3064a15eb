// A build without ROS 1 (OMNINAV_WITH_ROS=OFF): bags are refused with a clear message.

#include "omninav/core/errors.h"
#include "omninav/io/bag.h"

namespace omninav::io {

bool BagSupport() { return false; }

std::unique_ptr<RecordSource> OpenBag(const std::string& path, const ReadOptions&) {
  throw InputError(path, "this omninav was built without ROS 1 (OMNINAV_WITH_ROS=OFF): no bags");
}

long WriteBag(RecordSource&, const RosOptions&, const std::string& path) {
  throw InputError(path, "this omninav was built without ROS 1 (OMNINAV_WITH_ROS=OFF): no bags");
}

}  // namespace omninav::io
