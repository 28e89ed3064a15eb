#include "omninav/pipeline/egomotion.h"
#include "omninav/core/enum_names.h"

#include <filesystem>

#include "omninav/egomotion/estimator.h"
#include "omninav/egomotion/evaluation.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/config_io.h"
#include "omninav/io/record_source.h"
#include "omninav/pipeline/log_input.h"
#include "omninav/viz/map_picture.h"

namespace omninav::pipeline {

std::string EvaluateEgomotion(const std::string& log, const std::string& out,
                              const EgomotionRunOptions& options) {
  Config config;
  if (!options.config_path.empty()) config = io::LoadConfig(options.config_path);
  egomotion::EstimatorOptions estimator = config.egomotion.estimator;
  if (options.method) estimator.method = *options.method;
  if (options.odometry) estimator.odometry = *options.odometry;
  estimator.odometry = egomotion::ResolveOdometry(estimator.odometry,
                                                  egomotion::TrackingSite::kScanToScanEvaluation);
  io::ReadOptions read = ReadOptionsFor(config, options.skip_bad);
  read.load_images = false;  // the LRF alone
  auto source = io::OpenLog(log, read);
  io::StagedDirectory dir(out, options.force);
  egomotion::EvaluationTrajectories trajectories;
  const egomotion::EvaluationSummary summary = egomotion::EvaluateLog(
      *source, estimator, dir.path(), options.progress, options.baselines, &trajectories);
  const std::string method = NameOf(estimator.method);
  viz::WriteTrajectoryFigure((std::filesystem::path(dir.path()) / "trajectory.png").string(),
                             trajectories.reference, "reference", trajectories.odometry,
                             {{&trajectories.estimate, "ego-motion (" + method + ")"}});
  dir.Commit();
  return log + " (method " + method + ", odometry " + NameOf(estimator.odometry) + ") -> " + out +
         "\n" + egomotion::FormatSummary(summary);
}

}  // namespace omninav::pipeline
