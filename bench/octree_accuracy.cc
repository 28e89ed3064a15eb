// How much of the OctoMap tree is the world: for each bundled world and seed, records a log
// with the simulator, maps it with truth poses, and measures the tree's occupied voxels
// against the world's prisms - the share whose centre lies more than 10 cm from every
// object ("off"), and how many of the objects the tree hits at all (a voxel within 10 cm).
// Beside it, in the same run, the tree as it was before it was the store (hits only: misses
// that change nothing, every stereo surface at any range, no LRF returns), and, object by
// object, those that tree hit and this one does not ("lost", listed by world-file line).
//
//   build/bench/octree_accuracy [--seeds "1 2 3"] [--config FILE] [WORLD.yaml ...]
//   (default: every world in data/worlds; worlds with walkers are skipped)

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "omninav/core/options.h"
#include "omninav/io/config_io.h"
#include "omninav/io/record_source.h"
#include "omninav/mapping/height_tree.h"
#include "omninav/mapping/log_mapper.h"
#include "omninav/mapping/voxels.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"
#include "world_args.h"

namespace {

namespace fs = std::filesystem;
using omninav::sim::WorldObject;

// Distance from p to the prism (0 inside).
double Distance(const WorldObject& o, const Eigen::Vector3d& p) {
  double dxy = 0.0;
  if (o.type == WorldObject::Type::kCylinder) {
    dxy = std::max(0.0, (p.head<2>() - o.center).norm() - o.radius_m);
  } else {
    const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
    const Eigen::Vector2d d = p.head<2>() - o.center;
    const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    const Eigen::Vector2d out = (local.cwiseAbs() - 0.5 * o.size).cwiseMax(0.0);
    dxy = out.norm();
  }
  const double dz = std::max({0.0, o.z_min_m - p.z(), p.z() - o.z_max_m});
  return std::hypot(dxy, dz);
}

struct Figures {
  long voxels = 0, off = 0;
  long within_20cm = 0, beyond_30cm = 0;
  int objects = 0, hit = 0;
  std::vector<char> hit_objects;  // per object of the world
  double off_share() const { return voxels ? static_cast<double>(off) / voxels : 0.0; }
};

// The tree before it was the store: a miss changes no voxel (log-odds 0), a surface goes in
// at any range, and the LRF's returns do not.
omninav::Config HitsOnly(omninav::Config config) {
  config.mapping.octree_prob_miss = 0.5;
  config.mapping.octree_max_halfwidth_m = 1e9;
  config.mapping.octree_lrf_hits = false;
  return config;
}

Figures Measure(const omninav::sim::World& world, const octomap::OcTree& tree) {
  Figures f;
  std::vector<char> hit(world.objects.size(), 0);
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    omninav::mapping::ForEachVoxel(it.getCoordinate(), it.getSize(), res,
                                   [&](const octomap::point3d& c) {
                                     const Eigen::Vector3d p(c.x(), c.y(), c.z());
                                     ++f.voxels;
                                     double nearest = 1e9;
                                     for (size_t i = 0; i < world.objects.size(); ++i) {
                                       const double d = Distance(world.objects[i], p);
                                       nearest = std::min(nearest, d);
                                       if (d <= 0.10) hit[i] = 1;
                                     }
                                     f.off += nearest > 0.10;
                                     f.within_20cm += nearest <= 0.20;
                                     f.beyond_30cm += nearest > 0.30;
                                   });
  }
  if (std::getenv("OCTREE_ACCURACY_MISSED")) {
    for (size_t i = 0; i < hit.size(); ++i) {
      if (!hit[i]) std::printf("  not hit: line %d\n", world.objects[i].source_line);
    }
  }
  f.objects = static_cast<int>(world.objects.size());
  f.hit = static_cast<int>(std::count(hit.begin(), hit.end(), 1));
  f.hit_objects = std::move(hit);
  return f;
}

// The log mapped with truth poses; the figures of the tree map.bt would hold.
Figures MapAndMeasure(const omninav::sim::World& world, const std::string& log,
                      const omninav::Config& config) {
  using namespace omninav;
  auto source = io::OpenLog(log);
  mapping::MapBuilder map(config.mapping, source->sensors());
  mapping::MapLogOptions run;
  run.pose_source = mapping::PoseSource::kTruth;
  mapping::MapLog(*source, &map, run);
  map.Finish();
  return Measure(world, *map.octree().ToOcTree());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace omninav;
  bench::WorldArgs args = bench::ParseWorldArgs(argc, argv, {1, 2, 3});
  const std::vector<int>& seeds = args.seeds;
  const Config& config = args.config;
  std::vector<std::string>& worlds = args.worlds;
  if (worlds.empty()) {
    for (const auto& e : fs::directory_iterator(fs::path(OMNINAV_SOURCE_DIR) / "data/worlds")) {
      if (e.path().extension() == ".yaml") worlds.push_back(e.path().string());
    }
    std::sort(worlds.begin(), worlds.end());
  }
  const fs::path work = fs::temp_directory_path() / ("octree_accuracy." + std::to_string(getpid()));
  fs::create_directories(work);
  std::printf("%-16s %4s %8s %11s %7s %7s %7s %5s %9s %6s\n", "world", "seed", "voxels",
              "off (>10cm)", "<=20cm", ">30cm", "objects", "hit", "hit before", "lost");
  double worst = 0.0;
  int lost_total = 0;
  try {
    for (const std::string& path : worlds) {
      const sim::World world = sim::LoadWorld(path);
      if (!world.walkers.empty()) {
        // The tree of a world with people holds where they walked, which no static prism
        // explains: that is the mover handling's measure (issue 17), not the tree's.
        std::printf("%-16s skipped: it has walkers\n", world.name.c_str());
        continue;
      }
      for (int seed : seeds) {
        SimulatorOptions sim_options;
        sim_options.seed = static_cast<uint64_t>(seed);
        const std::string log = (work / "log").string();
        sim::SimulateLog(world, SensorConfig{}, sim_options, log, /*overwrite=*/true);
        const Figures f = MapAndMeasure(world, log, config);
        const Figures before = MapAndMeasure(world, log, HitsOnly(config));
        std::string lost;
        int n_lost = 0;
        for (size_t i = 0; i < f.hit_objects.size(); ++i) {
          if (!before.hit_objects[i] || f.hit_objects[i]) continue;
          ++n_lost;
          lost += " " + std::to_string(world.objects[i].source_line);
        }
        lost_total += n_lost;
        worst = std::max(worst, f.off_share());
        auto pct = [&](long n) { return f.voxels ? 100.0 * n / f.voxels : 0.0; };
        std::printf("%-16s %4d %8ld %10.1f%% %6.1f%% %6.1f%% %7d %5d %9d %6d%s%s\n",
                    fs::path(path).stem().c_str(), seed, f.voxels, 100.0 * f.off_share(),
                    pct(f.within_20cm), pct(f.beyond_30cm), f.objects, f.hit, before.hit, n_lost,
                    lost.empty() ? "" : "  lines", lost.c_str());
        std::printf("%-16s %4s %8ld %10.1f%%   (before: hits only)\n", "", "", before.voxels,
                    100.0 * before.off_share());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octree_accuracy: %s\n", e.what());
    fs::remove_all(work);
    return 2;
  }
  fs::remove_all(work);
  std::printf("worst share of occupied voxels off the objects: %.1f%%\n", 100.0 * worst);
  std::printf("objects the hits-only tree hit and this one does not: %d\n", lost_total);
  return 0;
}
