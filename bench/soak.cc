// Soak: the live navigation loop (ego-motion fused with odometry, both map layers, OctoMap
// heights, planning) driven for a long simulated run down a 1.2 km corridor with pillars, in
// window mode (the map beyond a 20 m square round the robot is freed as it goes). Prints the
// resident memory of the process and the map's own memory once a simulated minute, then the
// growth after warm-up. With --max-growth-mb it fails (exit 1) when the resident memory grew
// by more than that between the end of the warm-up and the end of the run.
//
//   build/bench/soak [--minutes M (default 30)] [--warmup M (whole minutes, default 5)] [--seed N]
//                    [--max-growth-mb X] [--no-window]

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "omninav/core/statistics.h"
#include "omninav/nav/navigate.h"

namespace {

double ResidentMb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

omninav::sim::WorldObject Box(double cx, double cy, double sx, double sy, double z_max,
                              bool textured = true) {
  omninav::sim::WorldObject o;
  o.type = omninav::sim::WorldObject::Type::kBox;
  o.center = {cx, cy};
  o.size = {sx, sy};
  o.z_min_m = 0.0;
  o.z_max_m = z_max;
  o.textured = textured;
  return o;
}

// A corridor 3.6 m wide and `length_m` long; pillars and low boxes along both walls every few
// metres, so that the LRF always has structure to match and the stereo low obstacles.
omninav::sim::World LongCorridor(double length_m) {
  omninav::sim::World w;
  w.name = "soak corridor";
  w.objects.push_back(Box(length_m / 2, -1.85, length_m + 2, 0.1, 2.5));
  w.objects.push_back(Box(length_m / 2, 1.85, length_m + 2, 0.1, 2.5));
  w.objects.push_back(Box(-1.0, 0.0, 0.1, 3.8, 2.5));
  w.objects.push_back(Box(length_m + 1, 0.0, 0.1, 3.8, 2.5));
  for (double x = 3.0; x < length_m - 2; x += 3.7) {
    const int k = static_cast<int>(x / 3.7);
    const double side = k % 2 ? 1.0 : -1.0;
    if (k % 3 == 0) {
      w.objects.push_back(Box(x, side * 1.5, 0.5, 0.5, 0.3));  // low box by the wall
    } else {
      omninav::sim::WorldObject c;
      c.type = omninav::sim::WorldObject::Type::kCylinder;
      c.center = {x, side * 1.55};
      c.radius_m = 0.12;
      c.z_max_m = 2.0;
      w.objects.push_back(c);
    }
  }
  w.start = omninav::Pose2(0.0, 0.0, 0.0);
  w.goal = Eigen::Vector2d(length_m - 1.0, 0.0);
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace omninav;
  double minutes = 30.0, warmup = 5.0, max_growth_mb = -1.0;
  uint64_t seed = 1;
  bool window = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--minutes") && i + 1 < argc) {
      minutes = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--warmup") && i + 1 < argc) {
      warmup = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (!std::strcmp(argv[i], "--max-growth-mb") && i + 1 < argc) {
      max_growth_mb = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--no-window")) {
      window = false;
    } else {
      std::fprintf(stderr,
                   "usage: soak [--minutes M] [--warmup M] [--seed N] [--max-growth-mb X] "
                   "[--no-window]\n");
      return 64;
    }
  }
  if (warmup >= minutes) warmup = minutes / 2;
  const sim::World world = LongCorridor(1200.0);
  nav::NavOptions o;
  o.goal = *world.goal;
  o.seed = seed;
  o.time_limit_s = minutes * 60.0;
  o.window_mode = window;
  o.look_around_timeout_s = 1e9;  // a long run: never give up
  std::printf("soak: %.0f simulated minutes, window mode %s, seed %llu\n", minutes,
              window ? "on" : "off", static_cast<unsigned long long>(seed));
  std::printf("%8s %10s %12s %12s %10s\n", "minute", "x (m)", "RSS (MB)", "map (MB)", "cycles");
  std::vector<double> rss;  // per minute
  double next_minute = 1.0;
  long cycles = 0;
  o.on_cycle = [&](const nav::CycleView& c) {
    ++cycles;
    if (c.time_s < next_minute * 60.0) return;
    rss.push_back(ResidentMb());
    std::printf("%8.0f %10.1f %12.1f %12.1f %10ld\n", next_minute, c.world_T_robot.x, rss.back(),
                static_cast<double>(c.map->MemoryBytes()) / 1048576.0, cycles);
    std::fflush(stdout);
    next_minute += 1.0;
  };
  const nav::NavResult r = nav::Navigate(world, SensorConfig{}, o);
  std::printf("outcome %s after %.0f s, %.1f m driven, %ld cycles, %zu stereo frames\n",
              omninav::NameOf(r.outcome), r.time_s, r.path_length_m, r.cycles, r.stereo_ms.size());
  std::printf("full cycle median %.2f ms, p95 %.2f ms, max %.2f ms\n",
              Percentile(r.full_cycle_ms, 0.5), Percentile(r.full_cycle_ms, 0.95),
              r.full_cycle_ms.empty()
                  ? 0.0
                  : *std::max_element(r.full_cycle_ms.begin(), r.full_cycle_ms.end()));
  const size_t w = static_cast<size_t>(warmup);
  if (rss.size() <= w || w == 0) {
    std::printf("run too short for a growth figure\n");
    return 0;
  }
  const double growth = rss.back() - rss[w - 1];
  std::printf("resident memory: %.1f MB after %zu min (warm-up), %.1f MB at the end: %+.1f MB\n",
              rss[w - 1], w, rss.back(), growth);
  if (max_growth_mb >= 0 && growth > max_growth_mb) {
    std::printf("FAIL: grew by more than %.1f MB\n", max_growth_mb);
    return 1;
  }
  return 0;
}
