// One full map update per frame - reprojection, the OctoMap tree's hits and misses, both
// layers, classification and fusion of the 200 x 200 window - beside OctoMap's own
// insertPointCloud of the same cloud (3D ray casting of every pixel: free voxels along each
// ray, the endpoint occupied) and beside insertPointCloud of the obstacle points alone with
// lazy evaluation (a hit-and-ray update of the points omninav puts into the tree). A plain
// timing program: medians over frames of the simulated lab, one core.
//
//   build/bench/bench_map_update [--frames N] [--rounds R] [--no-baseline]

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "omninav/core/statistics.h"
#include "omninav/mapping/map_builder.h"
#include "omninav/mapping/map_export.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/sim/world_io.h"
#include "omninav/stereo/disparity_cloud.h"

namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 40;
  int rounds = 3;
  bool baseline = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-baseline")) {
      baseline = false;  // for profiling ours alone
    } else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
      frames = std::stoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc) {
      rounds = std::stoi(argv[++i]);
    }
  }
  using namespace omninav;
  const sim::World world =
      sim::LoadWorld(std::string(OMNINAV_SOURCE_DIR) + "/data/worlds/lab.yaml");
  const sim::RayCaster caster(world);
  const SensorConfig sensors;
  const SimulatorOptions noisy;
  sim::StereoSimulator stereo(caster, sensors.stereo, noisy, 1);
  sim::LrfSimulator lrf(caster, sensors.lrf, noisy, 2);
  // Poses across the room, 0.1 m apart, as at 10 Hz and 0.4 m/s... give or take.
  std::vector<Pose2> poses;
  std::vector<StereoRecord> images;
  std::vector<LaserRecord> scans;
  for (int i = 0; i < frames; ++i) {
    poses.emplace_back(0.5 + 0.1 * i, -0.5 + 0.01 * i, 0.1);
    images.push_back(stereo.Frame(0.1 * i, poses.back()));
    scans.push_back(lrf.Scan(0.1 * i, poses.back()));
  }

  // omninav: every frame in full, timed frame by frame.
  std::vector<double> ours_ms;
  io::GrayMap window;
  long points = 0, hits = 0, misses = 0;
  for (int round = 0; round < rounds; ++round) {
    mapping::MapBuilder map(MappingOptions{}, sensors);
    for (int i = 0; i < frames; ++i) {
      const auto t0 = Clock::now();
      map.InsertStereo(images[i].disparity, poses[i]);
      map.InsertScan(scans[i], poses[i]);
      window = mapping::FreeSpaceImage(map, map.Window(poses[i]));
      ours_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    points = map.counters().stereo_points / frames;
    hits = map.counters().obstacle_voxels_inserted / frames;
    misses = map.counters().voxels_looked_through / frames;
  }

  // OctoMap's insertPointCloud of the same reprojected cloud, from the stereo viewpoint.
  const stereo::OmniStereoModel model(sensors.stereo);
  std::vector<double> octomap_ms, obstacle_ms;
  const MappingOptions defaults;
  for (int round = 0; baseline && round < rounds; ++round) {
    octomap::OcTree tree(0.05), obstacle_tree(0.05);
    stereo::StereoPoints pts;
    pcl::PointCloud<pcl::PointXYZ> world_cloud;
    for (int i = 0; i < frames; ++i) {
      stereo::ReprojectDisparity(images[i].disparity, model, &pts);
      stereo::RobotToWorld(pts.cloud, poses[i], &world_cloud);
      octomap::Pointcloud cloud, obstacles;
      cloud.reserve(world_cloud.size());
      for (size_t k = 0; k < world_cloud.size(); ++k) {
        const auto& p = world_cloud[k];
        cloud.push_back(p.x, p.y, p.z);
        const double rho = std::hypot(pts.cloud[k].x, pts.cloud[k].y);
        if (p.z > defaults.floor_margin_m && p.z < sensors.robot.height_m &&
            rho <= defaults.stereo_max_range_m) {
          obstacles.push_back(p.x, p.y, p.z);
        }
      }
      const octomap::point3d origin(static_cast<float>(poses[i].x), static_cast<float>(poses[i].y),
                                    static_cast<float>(sensors.stereo.mount.z));
      auto t0 = Clock::now();
      tree.insertPointCloud(cloud, origin);
      octomap_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      t0 = Clock::now();
      obstacle_tree.insertPointCloud(obstacles, origin, -1.0, /*lazy_eval=*/true);
      obstacle_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
  }

  const double ours = Median(ours_ms);
  if (octomap_ms.empty()) octomap_ms.push_back(0.0);
  if (obstacle_ms.empty()) obstacle_ms.push_back(0.0);
  const double theirs = Median(octomap_ms);
  const double obstacles_only = Median(obstacle_ms);
  std::printf(
      "frames: %d x %d rounds of the lab, %ld stereo points per frame, tree updates per frame: "
      "%ld hits, %ld misses\n",
      frames, rounds, points, hits, misses);
  std::printf("%-44s %10s %10s\n", "per frame (one core)", "median ms", "p95 ms");
  std::printf("%-44s %10.2f %10.2f\n", "omninav full update (stereo+LRF+fusion)", ours,
              Percentile(ours_ms, 0.95));
  std::printf("%-44s %10.2f %10.2f\n", "octomap insertPointCloud (same cloud)", theirs,
              Percentile(octomap_ms, 0.95));
  std::printf("%-44s %10.2f %10.2f\n", "octomap insertPointCloud (obstacles, lazy)", obstacles_only,
              Percentile(obstacle_ms, 0.95));
  std::printf("ratios: full cloud / omninav %.1fx, obstacle points / omninav %.2fx\n",
              theirs / ours, obstacles_only / ours);
  return 0;
}
