#include "omninav/pipeline/simulate.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "omninav/core/errors.h"
#include "omninav/io/config_io.h"
#include "omninav/io/sensor_config_io.h"
#include "omninav/sim/simulate.h"
#include "omninav/sim/world_io.h"
#include "omninav/viz/map_picture.h"
#include "printf.h"

namespace omninav::pipeline {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Summary(const std::string& out, const sim::SimulationResult& r,
                    const SimulatorOptions& options, const SensorConfig& sensors) {
  const bool pairs = options.stereo == StereoInput::kImages;
  const std::string stereo =
      pairs ? Printf("stereo as image pairs of %dx%d pixels",
                     sensors.stereo.width * options.images.scale,
                     sensors.stereo.height * options.images.scale)
            : Printf("stereo matched %.1f%% of pixels", 100.0 * r.stereo_match_share);
  std::string text = Printf(
      "wrote %s: %.1f s, %.2f m travelled; %ld ODOM, %ld LASER, %ld %s, %ld TRUTH records; %s; "
      "odometry drifted %.3f m and %.2f deg\n",
      out.c_str(), r.duration_s, r.path_length_m, r.odom_records, r.laser_records, r.stereo_records,
      pairs ? "STEREO_PAIR" : "STEREO", r.truth_records, stereo.c_str(), r.odometry_error_m,
      r.odometry_heading_error_rad * 180.0 / M_PI);
  if (options.faults.any()) {
    text += Printf(
        "faults injected: %ld LRF scans dropped, %ld stereo frames blacked out, "
        "left wheel stuck for %.1f s, time stamp jitter %.3f s (1-sigma)\n",
        r.faults.lrf_scans_dropped, r.faults.stereo_frames_blacked_out, r.faults.stuck_wheel_s,
        options.faults.timestamp_jitter_s);
  }
  return text;
}

}  // namespace

std::string SimulateWorld(const std::string& world_path, const std::string& out,
                          const SimulateRunOptions& o) {
  Config config;
  if (!o.config_path.empty()) config = io::LoadConfig(o.config_path);
  SimulatorOptions options = config.simulator;
  if (o.seed) options.seed = *o.seed;
  if (o.no_noise) options.noise = false;
  if (o.stereo) options.stereo = *o.stereo;
  for (const std::string& f : o.faults) sim::ApplyFaultPreset(f, &options.faults);
  SensorConfig sensors;
  if (!o.sensors_path.empty()) sensors = io::LoadSensorConfig(o.sensors_path);
  const std::string world_text = ReadText(world_path);
  sim::World world = sim::ParseWorld(world_text, world_path);
  if (world.name.empty()) world.name = world_path;
  const sim::SimulationResult result =
      sim::SimulateLog(world, sensors, options, out, o.force, world_text, o.progress);
  viz::WriteLogPreview(out, (std::filesystem::path(out) / "truth" / "preview.png").string());
  return Summary(out, result, options, sensors);
}

}  // namespace omninav::pipeline
