#include "omninav/mapping/sensor_health.h"

#include <cmath>

#include "omninav/core/statistics.h"

namespace omninav::mapping {

StreamTiming AnalyzeStream(const std::vector<double>& times) {
  StreamTiming s;
  s.records = static_cast<long>(times.size());
  if (times.size() < 3) return s;
  std::vector<double> dt;
  dt.reserve(times.size() - 1);
  for (size_t i = 1; i < times.size(); ++i) dt.push_back(times[i] - times[i - 1]);
  s.median_period_s = Percentile(dt, 0.5);
  if (s.median_period_s <= 0) return s;
  std::vector<double> deviation;
  deviation.reserve(dt.size());
  for (const double d : dt) {
    deviation.push_back(std::fabs(d - s.median_period_s));
    if (d > 1.5 * s.median_period_s) {
      ++s.gaps;
      s.missing_records += std::lround(d / s.median_period_s) - 1;
      s.longest_gap_s = std::max(s.longest_gap_s, d);
    }
  }
  s.stamp_jitter_s = 1.4826 * Percentile(deviation, 0.5) / std::sqrt(2.0);
  return s;
}

OdometryCheck CheckOdometry(const Trajectory& odometry, const Trajectory& reference,
                            const std::vector<double>& times, const OdometryCheckOptions& options) {
  OdometryCheck c;
  // Stretches of about options.window_s: stamp errors do not add up over a stretch, a wheel
  // that slips or sticks does.
  size_t j = 0;
  for (size_t i = 1; i < times.size(); ++i) {
    if (times[i] - times[j] < options.window_s && i + 1 < times.size()) continue;
    const double t0 = times[j], t1 = times[i];
    j = i;
    const auto o0 = odometry.At(t0), o1 = odometry.At(t1);
    const auto r0 = reference.At(t0), r1 = reference.At(t1);
    if (!o0 || !o1 || !r0 || !r1) continue;
    ++c.steps;
    const Pose2 by_odometry = Between(*o0, *o1), by_reference = Between(*r0, *r1);
    const Pose2 error = Between(by_reference, by_odometry);
    const double heading_error = std::fabs(error.theta);
    c.max_heading_error_rad = std::max(c.max_heading_error_rad, heading_error);
    const bool disagrees =
        error.translation().norm() >
            options.translation_m + options.translation_share * by_reference.translation().norm() ||
        heading_error > options.heading_rad + options.heading_share * std::fabs(by_reference.theta);
    if (!disagrees) continue;
    ++c.disagreeing;
    if (!c.intervals.empty() && t0 - c.intervals.back().second <= options.merge_s) {
      c.intervals.back().second = t1;
    } else {
      c.intervals.emplace_back(t0, t1);
    }
  }
  return c;
}

}  // namespace omninav::mapping
