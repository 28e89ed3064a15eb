#include "omninav/pipeline/log_input.h"

#include "omninav/stereo/panorama_matcher.h"

namespace omninav::pipeline {

io::ReadOptions ReadOptionsFor(const Config& config, bool skip_bad,
                               const std::string& sensors_path) {
  io::ReadOptions options;
  options.skip_bad = skip_bad;
  options.sensors_path = sensors_path;
  options.clock = config.input.clock;
  options.ros = config.ros;
  // The images go once they are matched: a frame's pair is 36 times its disparity's bytes.
  options.match_pairs = [matcher = config.matcher](const StereoConfig& stereo, StereoRecord* r) {
    r->disparity = stereo::MatchPair(r->lower, r->upper, stereo, matcher);
    r->lower = r->upper = GrayImage{};
  };
  return options;
}

SensorConfig MappingSensors(const SensorConfig& log_sensors, const Config& config) {
  SensorConfig sensors = log_sensors;
  if (sensors.has_stereo && sensors.stereo.input == StereoInput::kImages) {
    sensors.stereo.disparity_sigma_px = config.matcher.disparity_sigma_px;
  }
  return sensors;
}

MappingOptions MappingOptionsFor(const SensorConfig& log_sensors, const Config& config) {
  MappingOptions options = config.mapping;
  if (log_sensors.has_stereo && log_sensors.stereo.input == StereoInput::kImages) {
    options.stereo_free_sight_gap_rows = config.matcher.free_sight_gap_rows;
    options.stereo_count_uncovered = config.matcher.count_uncovered;
    options.stereo_thin_obstacle_m = config.matcher.thin_obstacle_m;
  }
  return options;
}

}  // namespace omninav::pipeline
