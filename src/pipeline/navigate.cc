#include "omninav/pipeline/navigate.h"
#include "omninav/core/enum_names.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <variant>
#include <vector>

#include "omninav/io/config_io.h"

namespace omninav::pipeline {

LiveSummary NavigateLive(io::LiveInput& input, const SensorConfig& sensors,
                         const nav::NavigatorOptions& options, const Pose2& start,
                         const std::function<void(double, const planning::Command&)>& emit,
                         const std::function<void()>& check) {
  nav::Navigator robot(sensors, options, start);
  LiveSummary s;
  while (true) {
    if (check) check();
    const auto r = input.Next();
    if (!r) break;
    if (const auto* odom = std::get_if<OdomRecord>(&*r)) robot.AddOdometry(*odom);
    if (const auto* st = std::get_if<StereoRecord>(&*r)) robot.AddStereo(*st);
    if (const auto* scan = std::get_if<LaserRecord>(&*r)) {
      const nav::CycleResult c = robot.AddScan(*scan);
      emit(scan->time_s, c.command);
      ++s.cycles;
      s.unreachable = s.unreachable || c.unreachable;
      s.cycles_slowed_by_mover += c.slowed_by_mover;
    }
  }
  s.end = robot.Estimate();
  s.movers = robot.map().movers().Summary().movers;
  s.to_goal_m = (s.end.translation() - options.goal).norm();
  return s;
}

double MedianCycleMs(const nav::NavResult& result) {
  std::vector<double> ms = result.cycle_ms;
  if (ms.empty()) return 0.0;
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

std::string NavigateReport(const std::string& world, uint64_t seed, const nav::NavOptions& options,
                           const nav::NavResult& r) {
  const nlohmann::json j = {
      {"world", world},
      {"seed", seed},
      {"pose_source", NameOf(options.pose)},
      {"visibility", NameOf(options.mapping.visibility)},
      {"goal", {options.goal.x(), options.goal.y()}},
      {"outcome", NameOf(r.outcome)},
      {"time_s", r.time_s},
      {"path_length_m", r.path_length_m},
      {"min_clearance_m", r.min_clearance_m},
      {"min_walker_clearance_m",  // null: no walkers
       r.min_walker_clearance_m ? nlohmann::json(*r.min_walker_clearance_m)
                                : nlohmann::json(nullptr)},
      {"final_xy", {r.final_xy.x(), r.final_xy.y()}},
      {"cycles", r.cycles},
      {"movers", r.movers},
      {"cycles_slowed_by_mover_share",
       r.cycles ? static_cast<double>(r.cycles_slowed_by_mover) / r.cycles : 0.0},
      {"max_lateral_sigma_m", r.max_lateral_sigma_m},
      {"cycle_median_ms", MedianCycleMs(r)}};
  return j.dump(2) + "\n";
}

}  // namespace omninav::pipeline
