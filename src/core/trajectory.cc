#include "omninav/core/trajectory.h"

#include <algorithm>
#include <cassert>

#include "omninav/core/records.h"

namespace omninav {

double RecordTime(const Record& record) {
  return std::visit([](const auto& r) { return r.time_s; }, record);
}

void SetRecordTime(Record* record, double time_s) {
  std::visit([time_s](auto& r) { r.time_s = time_s; }, *record);
}

void Trajectory::Add(double time_s, const Pose2& pose) {
  assert(poses_.empty() || time_s >= poses_.back().time_s);
  poses_.push_back({time_s, pose});
}

std::optional<Pose2> Trajectory::At(double time_s) const {
  if (poses_.empty() || time_s < poses_.front().time_s || time_s > poses_.back().time_s) {
    return std::nullopt;
  }
  auto it = std::lower_bound(poses_.begin(), poses_.end(), time_s,
                             [](const StampedPose& p, double t) { return p.time_s < t; });
  if (it == poses_.begin()) return it->pose;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double span = b.time_s - a.time_s;
  if (span <= 0.0) return b.pose;
  return Interpolate(a.pose, b.pose, (time_s - a.time_s) / span);
}

double Trajectory::Length() const {
  double length = 0.0;
  for (size_t i = 1; i < poses_.size(); ++i) {
    length += (poses_[i].pose.translation() - poses_[i - 1].pose.translation()).norm();
  }
  return length;
}

}  // namespace omninav
