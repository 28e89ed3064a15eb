#include "omninav/io/log_summary.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "omninav/core/trajectory.h"

namespace omninav::io {

double StreamSummary::rate_hz() const {
  const double span = last_time_s - first_time_s;
  return (count >= 2 && span > 0.0) ? (count - 1) / span : 0.0;
}

LogSummary SummarizeLog(RecordSource& source) {
  LogSummary s;
  s.path = source.path();
  s.format = source.format();
  s.sensors = source.sensors();
  s.streams = {{"ODOM"}, {"LASER"}, {"STEREO"}, {"TRUTH"}};
  bool any = false;
  double first = 0.0;
  double last = 0.0;
  bool have_prev_truth = false;
  Pose2 prev_truth;
  while (auto record = source.Next()) {
    const double t = RecordTime(*record);
    StreamSummary& stream = s.streams[record->index()];
    if (stream.count == 0) stream.first_time_s = t;
    stream.last_time_s = t;
    ++stream.count;
    if (!any) first = t;
    any = true;
    last = t;
    if (const auto* truth = std::get_if<TruthRecord>(&*record)) {
      if (have_prev_truth) {
        s.truth_length_m += (truth->world_T_robot.translation() - prev_truth.translation()).norm();
      }
      prev_truth = truth->world_T_robot;
      have_prev_truth = true;
    }
    if (const auto* stereo = std::get_if<StereoRecord>(&*record)) {
      for (uint16_t v : stereo->disparity.data) s.stereo_matched_pixels += v != 0;
      s.stereo_pixels += static_cast<long>(stereo->disparity.data.size());
    }
  }
  s.duration_s = any ? last - first : 0.0;
  s.clocks = source.clocks();
  for (const StreamClock& clock : s.clocks) {
    for (StreamSummary& stream : s.streams) {
      if (stream.type == clock.stream) stream.clock = clock.Describe();
    }
  }
  if (s.format == "carmen") s.streams[3].clock = "the scans' (each reference pose is a scan's)";
  s.has_truth = s.streams[3].count > 0;
  s.skipped = source.skipped_count();
  s.dropped = source.dropped_count();
  s.dropped_reason = source.dropped_reason();
  s.skipped_examples = source.skipped();
  s.topics = source.topics();
  return s;
}

std::string FormatLogSummary(const LogSummary& s) {
  std::ostringstream out;
  char buf[256];
  out << "log:       " << s.path << " (" << s.format << ")\n";
  std::snprintf(buf, sizeof(buf), "duration:  %.2f s\n", s.duration_s);
  out << buf;
  const SensorConfig& c = s.sensors;
  std::snprintf(buf, sizeof(buf),
                "robot:     radius %.2f m, height %.2f m\n"
                "lrf:       %d beams from %.1f deg every %.3f deg, range max %.1f m, sigma "
                "%.3f m, at (%.2f, %.2f, %.2f) m yaw %.1f deg\n",
                c.robot.radius_m, c.robot.height_m, c.lrf.beams, c.lrf.angle_min_rad * 180 / M_PI,
                c.lrf.angle_increment_rad * 180 / M_PI, c.lrf.range_max_m, c.lrf.range_sigma_m,
                c.lrf.mount.x, c.lrf.mount.y, c.lrf.mount.z, c.lrf.mount.yaw * 180 / M_PI);
  out << buf;
  if (c.has_stereo) {
    std::snprintf(buf, sizeof(buf),
                  "stereo:    %dx%d panorama, focal %.1f px, v0 %.1f px, baseline %.3f m, "
                  "disparity sigma %.2f px, at height %.2f m\n",
                  c.stereo.width, c.stereo.height, c.stereo.focal_px, c.stereo.v0_px,
                  c.stereo.baseline_m, c.stereo.disparity_sigma_px, c.stereo.mount.z);
    out << buf;
  } else {
    out << "stereo:    none (LRF-only log)\n";
  }
  if (!s.topics.empty()) out << "topics:\n";
  for (const TopicSummary& t : s.topics) {
    std::snprintf(buf, sizeof(buf), "  %-24s %-28s %8ld  %6.2f Hz\n", t.name.c_str(),
                  t.type.c_str(), t.count, t.rate_hz);
    out << buf;
  }
  out << "records:\n";
  for (const StreamSummary& st : s.streams) {
    if (st.count == 0) {
      std::snprintf(buf, sizeof(buf), "  %-7s %8d\n", st.type.c_str(), 0);
    } else {
      std::snprintf(buf, sizeof(buf),
                    "  %-7s %8ld  %.2f .. %.2f s (%.2f s)  %6.2f Hz  clock: ", st.type.c_str(),
                    st.count, st.first_time_s, st.last_time_s, st.last_time_s - st.first_time_s,
                    st.rate_hz());
      out << buf << st.clock << "\n";
      continue;
    }
    out << buf;
  }
  if (s.stereo_pixels > 0) {
    std::snprintf(buf, sizeof(buf), "stereo matches: %.1f%% of pixels\n",
                  100.0 * s.stereo_matched_pixels / s.stereo_pixels);
    out << buf;
  }
  if (s.has_truth) {
    std::snprintf(buf, sizeof(buf), "truth:     yes%s, %.2f m travelled\n",
                  s.format == "carmen" ? " (the scans' corrected poses)" : "", s.truth_length_m);
  } else {
    std::snprintf(buf, sizeof(buf), "truth:     no\n");
  }
  out << buf;
  if (s.dropped > 0) out << "dropped:   " << s.dropped << " " << s.dropped_reason << "\n";
  if (s.skipped > 0) {
    out << "skipped:   " << s.skipped << " bad record(s)";
    if (!s.skipped_examples.empty()) {
      out << ", first at line " << s.skipped_examples.front().line << ": "
          << s.skipped_examples.front().reason;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace omninav::io
