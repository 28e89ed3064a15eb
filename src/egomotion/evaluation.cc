#include "omninav/egomotion/evaluation.h"
#include "omninav/core/statistics.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "nearest_points.h"
#include "omninav/core/errors.h"
#include "omninav/core/trajectory.h"
#include "omninav/egomotion/icp.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/tum.h"

namespace fs = std::filesystem;

namespace omninav::egomotion {
namespace {

// Poses of one trajectory at the scans, each beside the reference's at the same scan.
struct Associated {
  std::vector<Pose2> poses, reference;
  void Add(const Pose2& pose, const Pose2& ref) {
    poses.push_back(pose);
    reference.push_back(ref);
  }
  TrajectoryFigures Figures() const {
    return {ComputeAte(poses, reference), ComputeRpe(poses, reference, 1.0),
            ComputeRpe(poses, reference, 10.0)};
  }
};

// Whether each baseline got a pair within WithinSuccess of the reference (empty: not run, or
// no reference).
struct BaselineChecks {
  std::optional<bool> icp_identity_ok, icp_odometry_ok, odometry_ok;
};

// A pair's motion against the reference's (NAN where there is none), and the score the
// reference motion gets where the estimate missed.
struct PairError {
  Pose2 reference_motion;
  double m = NAN, deg = NAN, reference_score = NAN;
};

constexpr const char* kPairsHeader =
    "t_prev,t,dx,dy,dtheta,ref_dx,ref_dy,ref_dtheta,err_m,err_deg,source,point_inliers,"
    "line_pairs,degenerate,odometry_filled,disagreement_m,disagreement_deg,score,"
    "reference_score,ms,icp_identity_ok,icp_odometry_ok,odometry_ok\n";

// One pass over a log: each scan pair's estimate against the reference beside the
// baselines', accumulated into the trajectories, a row of pairs.csv per pair.
class LogEvaluation {
 public:
  LogEvaluation(const LrfConfig& lrf, const EstimatorOptions& options, bool baselines,
                EvaluationTrajectories* trajectories)
      : lrf_(lrf),
        robot_T_lrf_(lrf.mount.planar()),
        options_(options),
        trajectories_(trajectories) {
    s_.baselines = baselines;
    csv_ << kPairsHeader;
  }

  void Truth(const TruthRecord& t) {
    reference_ = t.world_T_robot;
    ref_tum_.Add(t.time_s, t.world_T_robot);
  }
  void Odometry(const OdomRecord& o) {
    odom_tum_.Add(o.time_s, o.odom_T_robot);
    odom_ = o.odom_T_robot;
  }
  void Scan(const LaserRecord& scan) {
    ScanFeatures cur = ComputeFeatures(scan, lrf_, options_);
    if (!prev_) Start(scan.time_s);
    if (trajectories_) {
      if (reference_) trajectories_->reference.Add(scan.time_s, *reference_);
      if (odom_ && odom_start_) {
        trajectories_->odometry.Add(scan.time_s, plot_start_ * Between(*odom_start_, *odom_));
      }
    }
    if (prev_) Pair(cur, scan.time_s);
    prev_ = std::move(cur);
    prev_t_ = scan.time_s;
    prev_reference_ = reference_;
    prev_odom_ = odom_;
  }
  EvaluationSummary Finish(const std::string& out_dir);

 private:
  // The first scan: the estimates start at its reference pose (or the origin).
  void Start(double t) {
    estimate_ = reference_.value_or(Pose2());
    plot_start_ = estimate_;
    icp_estimate_ = estimate_;
    est_tum_.Add(t, estimate_);
    odom_start_ = odom_;
    AddAtScan();
  }
  void Pair(const ScanFeatures& cur, double t);
  BaselineChecks RunBaselines(const ScanFeatures& cur, const std::optional<Pose2>& odom_motion,
                              bool have_reference, const Pose2& ref_lrf);
  PairError CompareWithReference(const ScanFeatures& cur, const std::optional<EgoMotionEstimate>& e,
                                 const Pose2& robot_motion);
  void AddAtScan() {
    if (!reference_) return;
    est_at_scans_.Add(estimate_, *reference_);
    if (s_.baselines) icp_at_scans_.Add(icp_estimate_, *reference_);
    if (odom_) odom_at_scans_.Add(*odom_, *reference_);
  }
  void WriteRow(double t, const Pose2& robot_motion, const PairError& err,
                const std::optional<EgoMotionEstimate>& e, double elapsed_ms,
                const BaselineChecks& checks);
  Pose2 ToRobot(const Pose2& lrf_motion) const {
    return robot_T_lrf_ * lrf_motion * robot_T_lrf_.inverse();
  }
  Pose2 ToLrf(const Pose2& robot_motion) const {
    return robot_T_lrf_.inverse() * robot_motion * robot_T_lrf_;
  }

  const LrfConfig lrf_;
  const Pose2 robot_T_lrf_;
  const EstimatorOptions& options_;
  EvaluationTrajectories* trajectories_;
  EvaluationSummary s_;
  std::ostringstream csv_;
  Trajectory est_tum_, odom_tum_, ref_tum_;  // written in the TUM format at the end
  std::optional<ScanFeatures> prev_;
  double prev_t_ = 0.0;
  std::optional<Pose2> reference_, prev_reference_;
  std::optional<Pose2> odom_, prev_odom_;  // the latest odometry pose at each scan
  std::optional<Pose2> odom_start_;        // odometry at the first scan, for the plot
  Pose2 plot_start_;
  Pose2 estimate_;      // accumulated, starting at the first reference pose (or the origin)
  Pose2 icp_estimate_;  // PCL ICP from odometry, accumulated the same way
  Associated est_at_scans_, icp_at_scans_, odom_at_scans_;
  std::vector<double> terr_, rerr_, ms_;
};

void LogEvaluation::Pair(const ScanFeatures& cur, double t) {
  ++s_.pairs;
  std::optional<Pose2> odom_motion;
  if (odom_ && prev_odom_) odom_motion = ToLrf(Between(*prev_odom_, *odom_));
  const auto t0 = std::chrono::steady_clock::now();
  const auto e = EstimateMotion(*prev_, cur, options_, odom_motion);
  const double elapsed =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ms_.push_back(elapsed);
  const Pose2 robot_motion = ToRobot(e ? e->prev_T_cur : Pose2());
  estimate_ = estimate_ * robot_motion;
  est_tum_.Add(t, estimate_);
  if (trajectories_) trajectories_->estimate.Add(t, estimate_);
  // The baselines, on the same pair, in the LRF frame.
  const bool have_reference = reference_ && prev_reference_;
  const Pose2 ref_lrf = have_reference ? ToLrf(Between(*prev_reference_, *reference_)) : Pose2();
  BaselineChecks checks;
  if (s_.baselines) checks = RunBaselines(cur, odom_motion, have_reference, ref_lrf);
  if (have_reference && odom_motion) {
    checks.odometry_ok = WithinSuccess(Between(ref_lrf, *odom_motion));
  }
  s_.icp_identity_success += checks.icp_identity_ok.value_or(false);
  s_.icp_odometry_success += checks.icp_odometry_ok.value_or(false);
  s_.odometry_success += checks.odometry_ok.value_or(false);
  s_.with_odometry += have_reference && odom_motion;
  const PairError err = CompareWithReference(cur, e, robot_motion);
  AddAtScan();
  if (e && e->degenerate) ++s_.degenerate;
  if (e && e->odometry_rejected) ++s_.odometry_rejected;
  if (e && Disagrees(*e, options_)) ++s_.disagreements;
  WriteRow(t, robot_motion, err, e, elapsed, checks);
}

// PCL ICP from identity and from odometry: every pair, for the accumulated trajectory (from
// identity without odometry); the success flags where there is a reference.
BaselineChecks LogEvaluation::RunBaselines(const ScanFeatures& cur,
                                           const std::optional<Pose2>& odom_motion,
                                           bool have_reference, const Pose2& ref_lrf) {
  BaselineChecks checks;
  IcpOptions o{0.5, 50, 1e-8};
  std::optional<Pose2> from_identity, from_odometry;
  if (have_reference || !odom_motion) {
    from_identity = IcpAlign(prev_->points, cur.points, Pose2(), o).prev_T_cur;
  }
  if (odom_motion) {
    o.max_correspondence_m = 0.2;
    from_odometry = IcpAlign(prev_->points, cur.points, *odom_motion, o).prev_T_cur;
  }
  if (have_reference) {
    checks.icp_identity_ok = WithinSuccess(Between(ref_lrf, *from_identity));
    if (from_odometry) checks.icp_odometry_ok = WithinSuccess(Between(ref_lrf, *from_odometry));
  }
  const Pose2 icp_lrf = from_odometry ? *from_odometry : *from_identity;
  icp_estimate_ = icp_estimate_ * ToRobot(icp_lrf);
  return checks;
}

PairError LogEvaluation::CompareWithReference(const ScanFeatures& cur,
                                              const std::optional<EgoMotionEstimate>& e,
                                              const Pose2& robot_motion) {
  PairError err;
  if (!reference_ || !prev_reference_) return err;
  err.reference_motion = Between(*prev_reference_, *reference_);
  const Pose2 off = Between(err.reference_motion, robot_motion);
  err.m = off.translation().norm();
  err.deg = std::fabs(off.theta) * 180.0 / M_PI;
  ++s_.with_reference;
  const bool ok = WithinSuccess(off);
  s_.success += ok;
  if (!ok && e && prev_->grid) {
    err.reference_score = prev_->grid->Score(cur.sparse, ToLrf(err.reference_motion));
    s_.misses_reference_aligns_better += err.reference_score > e->score;
  }
  terr_.push_back(err.m);
  rerr_.push_back(err.deg * M_PI / 180.0);
  s_.travelled_m += err.reference_motion.translation().norm();
  return err;
}

void LogEvaluation::WriteRow(double t, const Pose2& robot_motion, const PairError& err,
                             const std::optional<EgoMotionEstimate>& e, double elapsed_ms,
                             const BaselineChecks& checks) {
  auto flag = [](const std::optional<bool>& b) { return b ? (*b ? "1" : "0") : ""; };
  const Pose2& ref = err.reference_motion;
  char row[768];
  std::snprintf(
      row, sizeof(row),
      "%.6f,%.6f,%.5f,%.5f,%.6f,%.5f,%.5f,%.6f,%.5f,%.4f,%s,%d,%d,%d,%d,%.4f,%.3f,%.4f,%.4f,"
      "%.3f,%s,%s,%s\n",
      prev_t_, t, robot_motion.x, robot_motion.y, robot_motion.theta, ref.x, ref.y, ref.theta,
      err.m, err.deg, e ? e->source.c_str() : "none", e ? e->point_inliers : 0,
      e ? e->line_pairs : 0, e && e->degenerate ? 1 : 0, e && e->odometry_filled ? 1 : 0,
      e ? e->disagreement_m : 0.0, e ? e->disagreement_rad * 180.0 / M_PI : 0.0, e ? e->score : 0.0,
      err.reference_score, elapsed_ms, flag(checks.icp_identity_ok), flag(checks.icp_odometry_ok),
      flag(checks.odometry_ok));
  csv_ << row;
}

EvaluationSummary LogEvaluation::Finish(const std::string& out_dir) {
  if (reference_) s_.final_error_m = (estimate_.translation() - reference_->translation()).norm();
  s_.median_translation_error_m = Percentile(terr_, 0.5);
  s_.median_rotation_error_rad = Percentile(rerr_, 0.5);
  s_.median_ms = Percentile(ms_, 0.5);
  s_.p95_ms = Percentile(ms_, 0.95);
  s_.estimate_figures = est_at_scans_.Figures();
  s_.icp_odometry_figures = icp_at_scans_.Figures();
  s_.odometry_figures = odom_at_scans_.Figures();
  const fs::path dir(out_dir);
  io::WriteFileAtomic((dir / "pairs.csv").string(), csv_.str());
  io::WriteTum((dir / "trajectory.tum").string(), est_tum_);
  io::WriteTum((dir / "odometry.tum").string(), odom_tum_);
  if (!ref_tum_.empty()) io::WriteTum((dir / "reference.tum").string(), ref_tum_);
  io::WriteFileAtomic((dir / "summary.txt").string(), FormatSummary(s_));
  return s_;
}

}  // namespace

EvaluationSummary EvaluateLog(io::RecordSource& source, const EstimatorOptions& options,
                              const std::string& out_dir,
                              const std::function<void(double)>& progress, bool baselines,
                              EvaluationTrajectories* trajectories) {
  LogEvaluation evaluation(source.sensors().lrf, options, baselines, trajectories);
  while (auto r = source.Next()) {
    if (const auto* t = std::get_if<TruthRecord>(&*r)) {
      evaluation.Truth(*t);
    } else if (const auto* o = std::get_if<OdomRecord>(&*r)) {
      evaluation.Odometry(*o);
    } else if (const auto* scan = std::get_if<LaserRecord>(&*r)) {
      if (progress) progress(scan->time_s);
      evaluation.Scan(*scan);
    }
  }
  return evaluation.Finish(out_dir);
}

namespace {

std::string Ate(const TrajectoryFigures& f) {
  if (!f.ate) return "";
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f m", f.ate->rmse_m);
  return text;
}

std::string Rpe(const std::optional<RelativePoseError>& rpe) {
  if (!rpe) return "";
  char text[48];
  std::snprintf(text, sizeof(text), "%.3f m, %.2f deg", rpe->mean_translation_m,
                rpe->mean_rotation_rad * 180.0 / M_PI);
  return text;
}

// The ATE and RPE lines: the estimate's figure, then in brackets the baselines' (when they were
// run) and how many poses or pose pairs, e.g.
// "ATE: 0.123 m (PCL ICP from odometry 1.200 m, odometry alone 3.400 m; 1000 poses)".
std::string FormatTrajectoryFigures(const EvaluationSummary& s) {
  const TrajectoryFigures& est = s.estimate_figures;
  if (!est.ate) return "";  // no reference
  std::vector<std::pair<const char*, const TrajectoryFigures*>> baselines;
  if (s.baselines) {
    baselines = {{"PCL ICP from odometry", &s.icp_odometry_figures},
                 {"odometry alone", &s.odometry_figures}};
  }
  auto line = [&](const std::string& label, const std::string& figure, const char* separator,
                  const std::function<std::string(const TrajectoryFigures&)>& of,
                  const std::string& count) {
    std::string others;
    for (const auto& [name, figures] : baselines) {
      const std::string other = of(*figures);
      if (other.empty()) continue;
      others += (others.empty() ? "" : separator) + std::string(name) + " " + other;
    }
    return label + ": " + figure + " (" + (others.empty() ? "" : others + "; ") + count + ")\n";
  };
  std::string out = line("ATE", Ate(est), ", ", Ate, std::to_string(est.ate->count) + " poses");
  const std::pair<const char*, std::optional<RelativePoseError> TrajectoryFigures::*> rpes[] = {
      {"RPE over 1 m", &TrajectoryFigures::rpe_1m}, {"RPE over 10 m", &TrajectoryFigures::rpe_10m}};
  for (const auto& [label, member] : rpes) {
    const auto& rpe = est.*member;
    if (!rpe) {
      out += std::string(label) + ": none (the reference path is shorter)\n";
      continue;
    }
    out += line(
        label, Rpe(rpe), "; ",
        [member = member](const TrajectoryFigures& f) { return Rpe(f.*member); },
        std::to_string(rpe->count) + " pose pairs");
  }
  return out;
}

}  // namespace

std::string FormatSummary(const EvaluationSummary& s) {
  auto pct = [](long n, long of) { return of > 0 ? 100.0 * n / of : 0.0; };
  char buf[1536];
  std::snprintf(
      buf, sizeof(buf),
      "scan pairs: %ld (%ld with reference)\n"
      "success (within 10 cm and 2 deg): %.1f%% (misses the reference aligns better: %ld)\n"
      "median error: %.3f m, %.2f deg\n"
      "time per pair: median %.2f ms, 95th percentile %.2f ms\n"
      "degenerate: %ld, features and ICP disagreed: %ld, odometry rejected: %ld\n"
      "reference path %.1f m, accumulated estimate ends %.2f m off (%.1f%%)\n"
      "baselines on the same pairs: PCL ICP from identity (0.5 m) %.1f%%, "
      "from odometry (0.2 m) %.1f%%, odometry alone %.1f%%\n",
      s.pairs, s.with_reference, 100.0 * s.success_share(), s.misses_reference_aligns_better,
      s.median_translation_error_m, s.median_rotation_error_rad * 180.0 / M_PI, s.median_ms,
      s.p95_ms, s.degenerate, s.disagreements, s.odometry_rejected, s.travelled_m, s.final_error_m,
      s.travelled_m > 0 ? 100.0 * s.final_error_m / s.travelled_m : 0.0,
      pct(s.icp_identity_success, s.with_reference), pct(s.icp_odometry_success, s.with_odometry),
      pct(s.odometry_success, s.with_odometry));
  std::string out = buf;
  out += FormatTrajectoryFigures(s);
  return out;
}

namespace {

// The median distance of `cur`'s points (moved by prev_T_cur) to their nearest in `prev`.
std::optional<double> MedianResidual(const NearestPoints& prev, const Points2& cur,
                                     const Pose2& prev_T_cur) {
  std::vector<double> d;
  const Eigen::Matrix2d R = prev_T_cur.rotation();
  const Eigen::Vector2d t = prev_T_cur.translation();
  for (const auto& p : cur) {
    double d2 = 0.0;
    if (prev.Nearest(R * p + t, &d2) >= 0) d.push_back(std::sqrt(d2));
  }
  if (d.size() < 10) return std::nullopt;
  return Percentile(d, 0.5);
}

// The alignment of `pairs` of scans with each trajectory; `miss` says which pairs' motions
// disagree.
template <typename Miss>
PairAlignment CompareAlignment(const std::vector<const Points2*>& scans,
                               const std::vector<Pose2>& estimate,
                               const std::vector<Pose2>& reference,
                               const std::vector<std::pair<size_t, size_t>>& pairs,
                               double max_distance_m, Miss miss) {
  assert(scans.size() == estimate.size() && scans.size() == reference.size());
  PairAlignment a;
  std::vector<double> est, ref;
  for (const auto& [i, j] : pairs) {
    const NearestPoints first(*scans[i], max_distance_m);
    const Pose2 est_motion = Between(estimate[i], estimate[j]);
    const Pose2 ref_motion = Between(reference[i], reference[j]);
    const auto e = MedianResidual(first, *scans[j], est_motion);
    const auto r = MedianResidual(first, *scans[j], ref_motion);
    if (!e || !r) continue;
    ++a.pairs;
    est.push_back(*e);
    ref.push_back(*r);
    if (miss(Between(ref_motion, est_motion))) {
      ++a.misses;
      a.misses_estimate_tighter += *e < *r;
    }
  }
  a.median_estimate_m = Percentile(est, 0.5);
  a.median_reference_m = Percentile(ref, 0.5);
  return a;
}

}  // namespace

PairAlignment ComparePairAlignment(const std::vector<const Points2*>& scans,
                                   const std::vector<Pose2>& estimate,
                                   const std::vector<Pose2>& reference, double max_distance_m) {
  std::vector<std::pair<size_t, size_t>> consecutive;
  for (size_t i = 1; i < scans.size(); ++i) consecutive.emplace_back(i - 1, i);
  return CompareAlignment(scans, estimate, reference, consecutive, max_distance_m,
                          [](const Pose2& error) { return !WithinSuccess(error); });
}

PairAlignment CompareWindowAlignment(const std::vector<const Points2*>& scans,
                                     const std::vector<Pose2>& estimate,
                                     const std::vector<Pose2>& reference, double window_m,
                                     double off_rad, double max_distance_m) {
  return CompareAlignment(
      scans, estimate, reference, RpePairs(reference, window_m), max_distance_m,
      [off_rad](const Pose2& error) { return std::fabs(NormalizeAngle(error.theta)) > off_rad; });
}

}  // namespace omninav::egomotion
