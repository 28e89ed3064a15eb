// The navigation issue's closed-loop figures: for each world and seed, the simulated robot
// drives to the world's goal with ego-motion poses; prints each outcome and the share that
// reached the goal, collided, timed out or found it unreachable, and the cycle times.
//
//   build/bench/navigate_eval WORLD.yaml... [--seeds N] [--first-seed K] [--visibility M]
//                             [--pose egomotion|odometry|truth] [--odom fuse|none] [--goal X,Y]
//                             [--config FILE]

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "enum_arg.h"
#include "omninav/io/config_io.h"
#include "omninav/nav/navigate.h"
#include "omninav/sim/world_io.h"

int main(int argc, char** argv) {
  using namespace omninav;
  std::vector<std::string> worlds;
  int seeds = 20, first = 1;
  std::optional<VisibilityMode> visibility;
  PoseSource pose = PoseSource::kEgomotion;
  std::optional<egomotion::OdometryUse> odom;  // none: ego-motion from the scans alone
  Config config;  // --config: mapping, simulator and ego-motion sections
  std::optional<Eigen::Vector2d> goal;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--first-seed") && i + 1 < argc) {
      first = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--visibility") && i + 1 < argc) {
      visibility = bench::EnumArg<VisibilityMode>("--visibility", argv[++i]);
    } else if (!std::strcmp(argv[i], "--pose") && i + 1 < argc) {
      pose = bench::EnumArg<PoseSource>("--pose", argv[++i]);
    } else if (!std::strcmp(argv[i], "--config") && i + 1 < argc) {
      config = io::LoadConfig(argv[++i]);
    } else if (!std::strcmp(argv[i], "--odom") && i + 1 < argc) {
      odom = bench::EnumArg<egomotion::OdometryUse>("--odom", argv[++i]);
    } else if (!std::strcmp(argv[i], "--goal") && i + 1 < argc) {
      double x = 0, y = 0;
      if (std::sscanf(argv[++i], "%lf,%lf", &x, &y) != 2) {
        std::fprintf(stderr, "--goal: '%s' is not X,Y\n", argv[i]);
        return 64;
      }
      goal = Eigen::Vector2d(x, y);
    } else {
      worlds.push_back(argv[i]);
    }
  }
  if (worlds.empty()) {
    std::fprintf(stderr, "usage: %s WORLD.yaml... [--seeds N] [--visibility M] [--pose P]\n",
                 argv[0]);
    return 64;
  }
  try {
    for (const std::string& path : worlds) {
      const sim::World world = sim::LoadWorld(path);
      std::map<std::string, int> outcomes;
      std::vector<double> cycle_ms, stereo_ms, full_ms;
      double min_clearance = 1e9, min_walker = 1e9;
      std::vector<double> reached_s;
      long slowed = 0, cycles = 0;
      double max_sigma = 0.0;
      for (int seed = first; seed < first + seeds; ++seed) {
        nav::NavOptions o = nav::NavOptionsFrom(config);
        o.goal = goal ? *goal : world.goal.value_or(Eigen::Vector2d(0, 0));
        o.seed = static_cast<uint64_t>(seed);
        o.simulator.seed = o.seed;
        if (visibility) o.mapping.visibility = *visibility;
        o.pose = pose;
        if (odom) o.egomotion.odometry = *odom;
        const nav::NavResult r = nav::Navigate(world, SensorConfig{}, o);
        ++outcomes[omninav::NameOf(r.outcome)];
        cycle_ms.insert(cycle_ms.end(), r.cycle_ms.begin(), r.cycle_ms.end());
        stereo_ms.insert(stereo_ms.end(), r.stereo_ms.begin(), r.stereo_ms.end());
        full_ms.insert(full_ms.end(), r.full_cycle_ms.begin(), r.full_cycle_ms.end());
        min_clearance = std::min(min_clearance, r.min_clearance_m);
        min_walker = std::min(min_walker, r.min_walker_clearance_m.value_or(1e9));
        if (r.outcome == omninav::nav::NavOutcome::kReached) reached_s.push_back(r.time_s);
        slowed += r.cycles_slowed_by_mover;
        cycles += r.cycles;
        max_sigma = std::max(max_sigma, r.max_lateral_sigma_m);
        std::printf("%s seed %2d: %-11s %6.1f s %6.2f m, min clearance %.3f m, end (%.2f, %.2f)\n",
                    world.name.c_str(), seed, omninav::NameOf(r.outcome), r.time_s, r.path_length_m,
                    r.min_clearance_m, r.final_xy.x(), r.final_xy.y());
        std::fflush(stdout);
      }
      std::sort(cycle_ms.begin(), cycle_ms.end());
      std::sort(stereo_ms.begin(), stereo_ms.end());
      std::sort(full_ms.begin(), full_ms.end());
      auto med = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v[v.size() / 2]; };
      std::printf("== %s (%s poses, visibility %s): ", world.name.c_str(), NameOf(pose),
                  NameOf(visibility.value_or(nav::NavOptionsFrom(config).mapping.visibility)));
      for (const auto& [k, n] : outcomes) std::printf("%s %d/%d  ", k.c_str(), n, seeds);
      std::printf(
          "min clearance %.3f m; per cycle median: LRF (ego-motion, LRF update, planning) %.2f "
          "ms, stereo update %.2f ms, full cycle %.2f ms (p95 %.2f ms)\n",
          min_clearance, med(cycle_ms), med(stereo_ms), med(full_ms),
          full_ms.empty() ? 0.0 : full_ms[full_ms.size() * 95 / 100]);
      std::sort(reached_s.begin(), reached_s.end());
      std::printf(
          "   median time of the runs that reached the goal %.1f s; largest lateral pose "
          "sigma %.1f mm",
          med(reached_s), 1000.0 * max_sigma);
      if (!world.walkers.empty()) {
        std::printf("; walkers: min clearance %.3f m, cycles slowed by a mover %.1f%%", min_walker,
                    cycles ? 100.0 * slowed / cycles : 0.0);
      }
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "navigate_eval: %s\n", e.what());
    return 2;
  }
  return 0;
}
