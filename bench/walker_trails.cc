// Whether the maps let go of where people walked (issue 17): for each seed, records a log of
// a world with walkers, maps it with truth poses, and follows every cell a walker's footprint
// crossed. A crossing counts where the map showed the cell free before the walker came; it
// is freed in time when the fused map shows the cell free within 2 s after the walker's
// footprint left it. Prints the share freed in time, the worst delay, the crossings never
// freed, and the map's false-free share and coverage against the static truth.
//
//   build/bench/walker_trails [--seeds "1 2 3"] [--config FILE] [WORLD.yaml]
//   (default: data/worlds/corridor_walkers.yaml, seeds 1-5)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "omninav/io/config_io.h"
#include "omninav/io/map_server.h"
#include "omninav/io/record_source.h"
#include "omninav/mapping/log_mapper.h"
#include "omninav/mapping/map_evaluation.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"
#include "world_args.h"

namespace {

namespace fs = std::filesystem;
using omninav::mapping::CellIndex;

constexpr double kInTimeS = 2.0;

struct CellKey {
  int x, y;
  bool operator<(const CellKey& o) const { return x != o.x ? x < o.x : y < o.y; }
};

// One cell's current crossing: under a walker until `left_s`, waiting to be free again.
struct Crossing {
  double left_s = -1.0;
  bool was_free = false;  // the map showed it free before the walker came
  bool eligible = false;  // ... for the current crossing
  bool under = false;
};

struct Trails {
  long crossings = 0, in_time = 0, never = 0;
  double worst_s = 0.0;
  long movers = 0;
  omninav::mapping::MapAccuracy accuracy;
};

class TrailWatch {
 public:
  TrailWatch(const omninav::sim::World& world, const omninav::mapping::MapBuilder& map,
             double resolution)
      : world_(world), map_(map), res_(resolution) {}

  void At(double t) {
    for (auto& [key, c] : cells_) c.under = false;
    for (const omninav::sim::Walker& w : world_.walkers) MarkUnder(w, t);
    for (auto& [key, c] : cells_) {
      if (c.under || c.left_s < 0.0) continue;
      if (!c.eligible) {
        c.left_s = -1.0;
      } else if (map_.Free({key.x, key.y})) {
        Close(&c, t - c.left_s);
      } else if (t - c.left_s > kInTimeS) {
        late_[key] = c.left_s;  // late: its delay is measured on, up to the end of the log
        c.left_s = -1.0;
      }
    }
    for (auto it = late_.begin(); it != late_.end();) {
      if (map_.Free({it->first.x, it->first.y})) {
        ++trails_.crossings;
        trails_.worst_s = std::max(trails_.worst_s, t - it->second);
        it = late_.erase(it);
      } else {
        ++it;
      }
    }
  }

  Trails Finish() {
    trails_.crossings += static_cast<long>(late_.size());
    trails_.never += static_cast<long>(late_.size());
    return trails_;
  }

 private:
  // The cells under the walker's footprint now, and round it (kRingM) whether the map shows
  // them free: a crossing counts where the cell was free before the footprint reached it.
  void MarkUnder(const omninav::sim::Walker& w, double t) {
    constexpr double kRingM = 0.5;
    const Eigen::Vector2d center = w.At(t);
    const int r = static_cast<int>(std::ceil((w.radius_m + kRingM) / res_));
    const int cx = static_cast<int>(std::floor(center.x() / res_));
    const int cy = static_cast<int>(std::floor(center.y() / res_));
    for (int y = cy - r; y <= cy + r; ++y) {
      for (int x = cx - r; x <= cx + r; ++x) {
        const double d = (Eigen::Vector2d((x + 0.5) * res_, (y + 0.5) * res_) - center).norm();
        if (d > w.radius_m + kRingM) continue;
        Crossing& c = cells_[{x, y}];
        if (d > w.radius_m) {
          if (!c.under && c.left_s < 0.0) c.was_free = map_.Free({x, y});
          continue;
        }
        if (c.left_s < 0.0 && !c.under) c.eligible = c.was_free;  // a new crossing
        c.under = true;
        c.left_s = t;
      }
    }
  }
  void Close(Crossing* c, double delay) {
    ++trails_.crossings;
    trails_.in_time += delay <= kInTimeS;
    trails_.worst_s = std::max(trails_.worst_s, delay);
    c->left_s = -1.0;
  }

  const omninav::sim::World& world_;
  const omninav::mapping::MapBuilder& map_;
  double res_;
  std::map<CellKey, Crossing> cells_;
  std::map<CellKey, double> late_;  // cells not free 2 s after the walker left: since when
  Trails trails_;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace omninav;
  const bench::WorldArgs args = bench::ParseWorldArgs(argc, argv, {1, 2, 3, 4, 5});
  const std::vector<int>& seeds = args.seeds;
  const Config& config = args.config;
  const std::string world_path =
      args.worlds.empty() ? std::string(OMNINAV_SOURCE_DIR) + "/data/worlds/corridor_walkers.yaml"
                          : args.worlds.front();
  const fs::path work = fs::temp_directory_path() / ("walker_trails." + std::to_string(getpid()));
  fs::create_directories(work);
  std::printf("%-18s %5s %10s %14s %10s %8s %8s %12s %10s\n", "world", "seed", "crossings",
              "freed in 2 s", "worst s", "never", "movers", "false-free", "coverage");
  double worst_share = 1.0, worst_false_free = 0.0;
  try {
    const sim::World world = sim::LoadWorld(world_path);
    for (int seed : seeds) {
      SimulatorOptions sim_options = config.simulator;
      sim_options.seed = static_cast<uint64_t>(seed);
      const std::string log = (work / "log").string();
      sim::SimulateLog(world, SensorConfig{}, sim_options, log, /*overwrite=*/true);
      auto source = io::OpenLog(log);
      mapping::MapBuilder map(config.mapping, source->sensors());
      TrailWatch watch(world, map, config.mapping.grid.resolution_m);
      mapping::MapLogOptions run;
      run.pose_source = PoseSource::kTruth;
      run.progress = [&](double t) { watch.At(t); };
      const mapping::MapLogResult mapped = mapping::MapLog(*source, &map, run);
      map.Finish();
      Trails f = watch.Finish();
      f.movers = map.movers().Summary().movers;
      f.accuracy = mapping::EvaluateMap(
          map, io::ReadMapServer((fs::path(log) / "truth/occupancy.yaml").string()), mapped.truth);
      const double share = f.crossings ? static_cast<double>(f.in_time) / f.crossings : 1.0;
      worst_share = std::min(worst_share, share);
      worst_false_free = std::max(worst_false_free, f.accuracy.false_free_share());
      std::printf("%-18s %5d %10ld %13.1f%% %10.1f %8ld %8ld %11.3f%% %9.2f%%\n",
                  world.name.c_str(), seed, f.crossings, 100.0 * share, f.worst_s, f.never,
                  f.movers, 100.0 * f.accuracy.false_free_share(),
                  100.0 * f.accuracy.free_coverage());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walker_trails: %s\n", e.what());
    fs::remove_all(work);
    return 2;
  }
  fs::remove_all(work);
  std::printf("worst: %.1f%% of crossings freed within 2 s, false-free %.3f%% (truth poses)\n",
              100.0 * worst_share, 100.0 * worst_false_free);
  return 0;
}
