#pragma once

#include <functional>
#include <string>

#include "omninav/egomotion/estimator.h"
#include "omninav/io/record_source.h"

namespace omninav::egomotion {

struct EvaluationSummary {
  long pairs = 0;
  long with_reference = 0;
  long success = 0;  // within 10 cm and 2 degrees of the reference motion
  double median_translation_error_m = 0.0;
  double median_rotation_error_rad = 0.0;
  double median_ms = 0.0;
  double p95_ms = 0.0;
  long degenerate = 0;
  long disagreements = 0;
  double travelled_m = 0.0;    // along the reference
  double final_error_m = 0.0;  // accumulated estimate vs reference, at the end
  double success_share() const { return with_reference ? double(success) / with_reference : 0.0; }
};

// Runs the estimator over every consecutive scan pair of a log and writes, into the existing
// directory `out_dir`: pairs.csv (one row per pair: times, estimate, reference, errors,
// source, inliers, degeneracy, disagreement, ms), trajectory.tum, odometry.tum and, when the
// log has reference poses, reference.tum (TUM: t x y z qx qy qz qw). `progress` is called
// with each scan's time (may throw Interrupted).
EvaluationSummary EvaluateLog(io::RecordSource& source, const EstimatorOptions& options,
                              const std::string& out_dir,
                              const std::function<void(double)>& progress = {});

std::string FormatSummary(const EvaluationSummary& s);

}  // namespace omninav::egomotion
