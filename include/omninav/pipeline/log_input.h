#pragma once

#include "omninav/core/options.h"
#include "omninav/core/sensor_config.h"
#include "omninav/io/record_source.h"

namespace omninav::pipeline {

// How the commands read logs under a configuration: its clock rules and bag topics, and a
// log's STEREO_PAIR images matched into disparities by its stereo matcher (stereo::MatchPair
// with `stereo_matcher`), so that every reader after this sees disparities.
io::ReadOptions ReadOptionsFor(const Config& config, bool skip_bad = false,
                               const std::string& sensors_path = "");

// The sensors the mapper works with: the log's, but for a log of image pairs the disparity
// uncertainty is the configured matcher's stated one (StereoMatcherOptions::
// disparity_sigma_px), not one the log states.
SensorConfig MappingSensors(const SensorConfig& log_sensors, const Config& config);

// The mapping options for a log: `mapping`, but for a log of image pairs the columns' gap
// allowance and whether uncovered cells count as observed are the configured matcher's
// (StereoMatcherOptions::free_sight_gap_rows, count_uncovered): a matcher that fills what it
// cannot match with what is around it leaves no hole where a thin surface hides, so a gap in
// its output may be all there is of one.
MappingOptions MappingOptionsFor(const SensorConfig& log_sensors, const Config& config);

}  // namespace omninav::pipeline
