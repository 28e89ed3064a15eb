// Map accuracy on a simulated log with truth, for every visibility mode: the false-free
// share of truth-occupied observed cells (safety) and the share of truth-free cells within
// 3 m of the path that the free-space map calls free (coverage).
//
//   build/bench/map_accuracy LOG [--pose truth|odometry] [--config FILE] [--dump DIR]
//                            [--box X0 X1 Y0 Y1]
//
// A log of image pairs is matched with the configured matcher, as `omninav build` does.
// --box also prints the share of the box's cells that are stereo obstacles (a low obstacle
// that must be kept) and how many of them the free-space map calls free.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "enum_arg.h"
#include "omninav/core/enum_names.h"
#include "omninav/core/errors.h"
#include "omninav/io/config_io.h"
#include "omninav/io/map_server.h"
#include "omninav/io/record_source.h"
#include "omninav/mapping/log_mapper.h"
#include "omninav/mapping/map_evaluation.h"
#include "omninav/mapping/map_export.h"
#include "omninav/pipeline/log_input.h"
#include "omninav/viz/map_panel.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s LOG [--pose truth|odometry] [--config FILE] [--dump DIR]\n",
                 argv[0]);
    return 64;
  }
  const std::string log = argv[1];
  omninav::mapping::PoseSource pose = omninav::mapping::PoseSource::kTruth;
  omninav::Config config;
  std::string dump;
  double box[4] = {0, 0, 0, 0};
  bool with_box = false;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--box") && i + 4 < argc) {
      for (int k = 0; k < 4; ++k) box[k] = std::atof(argv[i + 1 + k]);
      with_box = true;
      i += 3;
    } else if (!std::strcmp(argv[i], "--pose")) {
      pose = omninav::bench::EnumArg<omninav::PoseSource>("--pose", argv[i + 1]);
      if (pose != omninav::PoseSource::kTruth && pose != omninav::PoseSource::kOdometry) {
        std::fprintf(stderr, "--pose: this bench maps with truth or odometry poses\n");
        return 64;
      }
    } else if (!std::strcmp(argv[i], "--dump")) {
      dump = argv[i + 1];
    } else if (!std::strcmp(argv[i], "--config")) {
      config = omninav::io::LoadConfig(argv[i + 1]);
    }
  }
  try {
    const omninav::io::GrayMap truth = omninav::io::ReadMapServer(
        (std::filesystem::path(log) / "truth" / "occupancy.yaml").string());
    std::printf("log %s, poses from %s\n", log.c_str(), NameOf(pose));
    std::printf("%-10s %14s %14s %10s %10s\n", "visibility", "false-free", "coverage", "frames",
                "rays kept");
    for (auto mode : {omninav::VisibilityMode::kOff, omninav::VisibilityMode::kRay,
                      omninav::VisibilityMode::kCell}) {
      auto source = omninav::io::OpenLog(log, omninav::pipeline::ReadOptionsFor(config));
      omninav::MappingOptions options =
          omninav::pipeline::MappingOptionsFor(source->sensors(), config);
      options.visibility = mode;
      omninav::mapping::MapBuilder map(
          options, omninav::pipeline::MappingSensors(source->sensors(), config));
      omninav::mapping::MapLogOptions run;
      run.pose_source = pose;
      const auto result = omninav::mapping::MapLog(*source, &map, run);
      const auto acc = omninav::mapping::EvaluateMap(map, truth, result.truth);
      if (!dump.empty()) {
        const std::string dir = dump + "/" + NameOf(mode);
        std::filesystem::create_directories(dir);
        map.Finish();
        const auto block = omninav::mapping::ExportBounds(map);
        omninav::mapping::WriteLayers(map, block, dir);
        omninav::mapping::WriteOctree(map, dir + "/map.bt");
        omninav::mapping::WriteObstacleCloud(map, dir + "/obstacles.pcd");
        omninav::viz::WritePanel(dir + "/panel.png", map, block, result.poses.poses().back().pose,
                                 &result.poses);
      }
      std::printf("%-10s %7.3f%% (%4ld) %7.2f%% (%5ld) %10ld %10ld\n", NameOf(mode),
                  100.0 * acc.false_free_share(), acc.false_free, 100.0 * acc.free_coverage(),
                  acc.free_near_path, result.stereo_frames, map.counters().stereo_rays_skipped);
      if (with_box) {
        int n = 0, obstacle = 0, free = 0;
        for (double y = box[2] + 0.025; y < box[3]; y += 0.05) {
          for (double x = box[0] + 0.025; x < box[1]; x += 0.05) {
            const auto c = omninav::mapping::WorldToCell({x, y}, options.grid.resolution_m);
            ++n;
            obstacle += map.StereoClass(c) == omninav::mapping::CellClass::kObstacle;
            free += map.Free(c);
          }
        }
        std::printf("%-10s box stereo obstacle %.1f%%, free %d of %d cells\n", NameOf(mode),
                    n ? 100.0 * obstacle / n : 0.0, free, n);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "map_accuracy: %s\n", e.what());
    return 2;
  }
  return 0;
}
