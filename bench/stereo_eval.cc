// The stereo matcher's own error (issue 16), against the simulator's geometry: for each
// world and seed, records a log with the simulator (for its truth poses and its noise-model
// disparities), renders the panoramic image pair at every n-th stereo frame's true pose,
// runs the configured matcher (stereo_matcher, default SGBM) and takes its disparity to the
// panorama, then compares both disparities - the matcher's and the noise model's - with the
// true disparity pixel by pixel, by the surface each pixel sees: the share of pixels with a
// disparity ("valid"), the share of those more than 1 px off, the median error. Also the
// matcher's time per frame (one core).
//
//   build/bench/stereo_eval [--seeds "1 2"] [--every N] [--config FILE] [WORLD.yaml ...]
//   (default: data/worlds/lab.yaml, seeds 1 2, every 4th frame)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "omninav/core/options.h"
#include "omninav/core/trajectory.h"
#include "omninav/io/config_io.h"
#include "omninav/io/log_reader.h"
#include "omninav/sim/panorama_renderer.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"
#include "omninav/stereo/panorama_matcher.h"

namespace {

namespace fs = std::filesystem;
using omninav::sim::SurfaceKind;

struct KindFigures {
  long pixels = 0, valid = 0, off = 0, far = 0;  // far: more than 1 px too small (too far)
  std::vector<float> errors;
  void Add(double truth, double measured) {
    ++pixels;
    if (measured <= 0.0) return;
    ++valid;
    const double e = std::fabs(measured - truth);
    off += e > 1.0;
    far += measured < truth - 1.0;
    errors.push_back(static_cast<float>(e));
  }
  double Median() {
    if (errors.empty()) return NAN;
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    return errors[errors.size() / 2];
  }
};

struct Figures {
  std::map<SurfaceKind, KindFigures> kinds;
  long spurious = 0, empty = 0;  // a disparity where no surface is within range
  void Add(const omninav::sim::PanoramaPair& pair, const omninav::DisparityImage& d, double scale) {
    for (int r = 0; r < d.height; ++r) {
      for (int c = 0; c < d.width; ++c) {
        const double measured = d.at(r, c) / scale;
        const auto kind = static_cast<SurfaceKind>(pair.kind.at<uint8_t>(r, c));
        if (kind == SurfaceKind::kNone) {
          ++empty;
          spurious += measured > 0.0;
          continue;
        }
        kinds[kind].Add(pair.truth_disparity.at<float>(r, c), measured);
      }
    }
  }
};

void Print(const char* what, Figures& f) {
  for (auto& [kind, k] : f.kinds) {
    std::printf(
        "  %-12s %-10s %8ld px  valid %5.1f%%  >1 px %5.1f%% (too far %5.1f%%)  median %.3f px\n",
        what, omninav::sim::SurfaceKindName(kind), k.pixels,
        k.pixels ? 100.0 * k.valid / k.pixels : 0.0, k.valid ? 100.0 * k.off / k.valid : 0.0,
        k.valid ? 100.0 * k.far / k.valid : 0.0, k.Median());
  }
  std::printf("  %-12s %-10s %8ld px  with a disparity %.2f%%\n", what, "no surface", f.empty,
              f.empty ? 100.0 * f.spurious / f.empty : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> worlds;
  std::string seeds = "1 2";
  int every = 4;
  omninav::Config config;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) {
      seeds = argv[++i];
    } else if (!std::strcmp(argv[i], "--every") && i + 1 < argc) {
      every = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--config") && i + 1 < argc) {
      config = omninav::io::LoadConfig(argv[++i]);
    } else {
      worlds.push_back(argv[i]);
    }
  }
  if (worlds.empty()) worlds.push_back(std::string(OMNINAV_SOURCE_DIR) + "/data/worlds/lab.yaml");
  const fs::path work = fs::temp_directory_path() / ("stereo_eval." + std::to_string(getpid()));
  const omninav::SensorConfig sensors;
  const omninav::ImageOptions& images = config.simulator.images;
  const omninav::StereoConfig fine =
      omninav::sim::PanoramaRenderer::Scaled(sensors.stereo, images.scale);
  std::printf("images %dx%d (scale %d), matcher %s, block %d\n", fine.width, fine.height,
              images.scale, config.matcher.kind == omninav::MatcherKind::kBm ? "bm" : "sgbm",
              config.matcher.block_size);
  for (const std::string& path : worlds) {
    const omninav::sim::World world = omninav::sim::LoadWorld(path);
    const omninav::sim::RayCaster caster(world);
    std::istringstream seed_list(seeds);
    for (int seed; seed_list >> seed;) {
      omninav::SimulatorOptions sim = config.simulator;
      sim.seed = static_cast<uint64_t>(seed);
      omninav::sim::SimulateLog(world, sensors, sim, work.string(), true);
      omninav::io::LogReader reader(work.string());
      omninav::Trajectory truth;
      std::vector<omninav::StereoRecord> frames;
      int n = 0;
      while (auto record = reader.Next()) {
        if (const auto* t = std::get_if<omninav::TruthRecord>(&*record)) {
          truth.Add(t->time_s, t->world_T_robot);
        }
        if (auto* s = std::get_if<omninav::StereoRecord>(&*record); s && n++ % every == 0) {
          frames.push_back(std::move(*s));
        }
      }
      omninav::sim::PanoramaRenderer renderer(caster, sensors.stereo, images,
                                              static_cast<uint64_t>(seed));
      Figures matcher, model;
      std::vector<double> ms;
      for (const omninav::StereoRecord& frame : frames) {
        const auto pose = truth.At(frame.time_s);
        if (!pose) continue;
        const omninav::sim::PanoramaPair pair = renderer.Render(*pose);
        const auto t0 = std::chrono::steady_clock::now();
        const omninav::DisparityImage panorama = omninav::stereo::MatchScaledPair(
            pair.lower, pair.upper, sensors.stereo, images.scale, config.matcher);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        matcher.Add(pair, panorama, sensors.stereo.disparity_scale);
        model.Add(pair, frame.disparity, sensors.stereo.disparity_scale);
      }
      std::sort(ms.begin(), ms.end());
      std::printf("%s seed %d: %zu frames, matcher %.1f ms per frame (median, one core)\n",
                  world.name.c_str(), seed, ms.size(), ms.empty() ? 0.0 : ms[ms.size() / 2]);
      Print("matcher", matcher);
      Print("noise model", model);
    }
  }
  fs::remove_all(work);
  return 0;
}
