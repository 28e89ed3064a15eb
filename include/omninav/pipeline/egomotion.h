#pragma once

#include <functional>
#include <optional>
#include <string>

#include "omninav/core/options.h"

namespace omninav::pipeline {

struct EgomotionRunOptions {
  std::string config_path;  // the configuration (egomotion, input); empty: the defaults
  // Over the configuration's egomotion.method and egomotion.odometry when given.
  std::optional<egomotion::Method> method;
  std::optional<egomotion::OdometryUse> odometry;
  bool baselines = true;  // PCL ICP from odometry and alone beside the estimate
  bool force = false;     // replace the output directory
  bool skip_bad = false;  // skip bad records (counted) instead of stopping
  // With each scan's time; may throw (Interrupted) to stop: nothing is then written.
  std::function<void(double)> progress;
};

// `omninav egomotion`: scan-to-scan ego-motion of one log (the scans alone unless the
// configuration or options say fuse), evaluated against the log's reference poses and beside
// the baselines; the report, the trajectories and trajectory.png (Fig. 9) written to out, all
// or nothing (io::StagedDirectory). Returns the summary to print.
std::string EvaluateEgomotion(const std::string& log, const std::string& out,
                              const EgomotionRunOptions& options);

}  // namespace omninav::pipeline
