#pragma once

#include <optional>
#include <vector>

#include "omninav/core/pose2.h"

namespace omninav {

struct StampedPose {
  double time_s = 0.0;
  Pose2 pose;
};

// A time-ordered sequence of poses with interpolation between samples.
class Trajectory {
 public:
  // Appends a pose; times must not decrease (asserted).
  void Add(double time_s, const Pose2& pose);
  // The pose at `time_s`, interpolated between the neighbouring samples; std::nullopt
  // outside [front time, back time] or when empty.
  std::optional<Pose2> At(double time_s) const;
  // Sum of the translation steps, in metres.
  double Length() const;

  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  const std::vector<StampedPose>& poses() const { return poses_; }

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace omninav
