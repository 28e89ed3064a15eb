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

}  // namespace

EvaluationSummary EvaluateLog(io::RecordSource& source, const EstimatorOptions& options,
                              const std::string& out_dir,
                              const std::function<void(double)>& progress, bool baselines,
                              EvaluationTrajectories* trajectories) {
  auto within = [](const Pose2& truth, const Pose2& estimate) {
    return WithinSuccess(Between(truth, estimate));
  };
  std::optional<Pose2> odom_start;  // odometry at the first scan, for the plot
  Pose2 plot_start;
  const LrfConfig lrf = source.sensors().lrf;
  const Pose2 robot_T_lrf = lrf.mount.planar();
  EvaluationSummary s;
  s.baselines = baselines;
  std::ostringstream csv;
  Trajectory est_tum, odom_tum, ref_tum;  // written in the TUM format at the end
  csv << "t_prev,t,dx,dy,dtheta,ref_dx,ref_dy,ref_dtheta,err_m,err_deg,source,point_inliers,"
         "line_pairs,degenerate,odometry_filled,disagreement_m,disagreement_deg,score,"
         "reference_score,ms,"
         "icp_identity_ok,icp_odometry_ok,odometry_ok\n";
  std::optional<ScanFeatures> prev;
  double prev_t = 0.0;
  std::optional<Pose2> reference, prev_reference;
  std::optional<Pose2> odom, prev_odom;  // the latest odometry pose at each scan
  Pose2 estimate;      // accumulated, starting at the first reference pose (or the origin)
  Pose2 icp_estimate;  // PCL ICP from odometry, accumulated the same way
  Associated est_at_scans, icp_at_scans, odom_at_scans;
  bool started = false;
  std::vector<double> terr, rerr, ms;
  while (auto r = source.Next()) {
    if (const auto* t = std::get_if<TruthRecord>(&*r)) {
      reference = t->world_T_robot;
      ref_tum.Add(t->time_s, t->world_T_robot);
      continue;
    }
    if (const auto* o = std::get_if<OdomRecord>(&*r)) {
      odom_tum.Add(o->time_s, o->odom_T_robot);
      odom = o->odom_T_robot;
      continue;
    }
    const auto* scan = std::get_if<LaserRecord>(&*r);
    if (scan == nullptr) continue;
    if (progress) progress(scan->time_s);
    ScanFeatures cur = ComputeFeatures(*scan, lrf, options);
    if (!started) {
      estimate = reference.value_or(Pose2());
      plot_start = estimate;
      icp_estimate = estimate;
      started = true;
      est_tum.Add(scan->time_s, estimate);
      odom_start = odom;
      if (reference) {
        est_at_scans.Add(estimate, *reference);
        if (baselines) icp_at_scans.Add(icp_estimate, *reference);
        if (odom) odom_at_scans.Add(*odom, *reference);
      }
    }
    if (trajectories) {
      if (reference) trajectories->reference.Add(scan->time_s, *reference);
      if (odom && odom_start) {
        trajectories->odometry.Add(scan->time_s, plot_start * Between(*odom_start, *odom));
      }
    }
    if (prev) {
      ++s.pairs;
      const auto t0 = std::chrono::steady_clock::now();
      std::optional<Pose2> odom_motion;
      if (odom && prev_odom) {
        odom_motion = robot_T_lrf.inverse() * Between(*prev_odom, *odom) * robot_T_lrf;
      }
      const auto e = EstimateMotion(*prev, cur, options, odom_motion);
      const double elapsed =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ms.push_back(elapsed);
      // The robot's motion from the LRF's.
      const Pose2 lrf_motion = e ? e->prev_T_cur : Pose2();
      const Pose2 robot_motion = robot_T_lrf * lrf_motion * robot_T_lrf.inverse();
      estimate = estimate * robot_motion;
      est_tum.Add(scan->time_s, estimate);
      if (trajectories) trajectories->estimate.Add(scan->time_s, estimate);
      // The baselines, on the same pair, in the LRF frame.
      std::optional<bool> icp_identity_ok, icp_odometry_ok, odometry_ok;
      const bool have_reference = reference && prev_reference;
      const Pose2 ref_lrf = have_reference ? robot_T_lrf.inverse() *
                                                 Between(*prev_reference, *reference) * robot_T_lrf
                                           : Pose2();
      if (baselines) {
        // Every pair, for the accumulated trajectory; the success flags where there is a
        // reference. Without odometry the trajectory takes the motion from identity.
        IcpOptions o{0.5, 50, 1e-8};
        std::optional<Pose2> from_identity, from_odometry;
        if (have_reference || !odom_motion) {
          from_identity = IcpAlign(prev->points, cur.points, Pose2(), o).prev_T_cur;
        }
        if (odom_motion) {
          o.max_correspondence_m = 0.2;
          from_odometry = IcpAlign(prev->points, cur.points, *odom_motion, o).prev_T_cur;
        }
        if (have_reference) {
          icp_identity_ok = within(ref_lrf, *from_identity);
          if (from_odometry) icp_odometry_ok = within(ref_lrf, *from_odometry);
        }
        const Pose2 icp_lrf = from_odometry ? *from_odometry : *from_identity;
        icp_estimate = icp_estimate * (robot_T_lrf * icp_lrf * robot_T_lrf.inverse());
      }
      if (have_reference && odom_motion) odometry_ok = within(ref_lrf, *odom_motion);
      s.icp_identity_success += icp_identity_ok.value_or(false);
      s.icp_odometry_success += icp_odometry_ok.value_or(false);
      s.odometry_success += odometry_ok.value_or(false);
      s.with_odometry += have_reference && odom_motion;
      char row[768];
      Pose2 ref_motion;
      double err_m = NAN, err_deg = NAN, ref_score = NAN;
      if (reference && prev_reference) {
        ref_motion = Between(*prev_reference, *reference);
        const Pose2 err = Between(ref_motion, robot_motion);
        err_m = err.translation().norm();
        err_deg = std::fabs(err.theta) * 180.0 / M_PI;
        ++s.with_reference;
        const bool ok = WithinSuccess(err);
        s.success += ok;
        if (!ok && e && prev->grid) {
          const Pose2 ref_lrf = robot_T_lrf.inverse() * ref_motion * robot_T_lrf;
          ref_score = prev->grid->Score(cur.sparse, ref_lrf);
          s.misses_reference_aligns_better += ref_score > e->score;
        }
        terr.push_back(err_m);
        rerr.push_back(err_deg * M_PI / 180.0);
        s.travelled_m += ref_motion.translation().norm();
      }
      if (reference) {
        est_at_scans.Add(estimate, *reference);
        if (baselines) icp_at_scans.Add(icp_estimate, *reference);
        if (odom) odom_at_scans.Add(*odom, *reference);
      }
      if (e && e->degenerate) ++s.degenerate;
      if (e && e->odometry_rejected) ++s.odometry_rejected;
      if (e && Disagrees(*e, options)) ++s.disagreements;
      auto flag = [](const std::optional<bool>& b) { return b ? (*b ? "1" : "0") : ""; };
      std::snprintf(
          row, sizeof(row),
          "%.6f,%.6f,%.5f,%.5f,%.6f,%.5f,%.5f,%.6f,%.5f,%.4f,%s,%d,%d,%d,%d,%.4f,%.3f,%.4f,%.4f,"
          "%.3f,%s,%s,%s\n",
          prev_t, scan->time_s, robot_motion.x, robot_motion.y, robot_motion.theta, ref_motion.x,
          ref_motion.y, ref_motion.theta, err_m, err_deg, e ? e->source.c_str() : "none",
          e ? e->point_inliers : 0, e ? e->line_pairs : 0, e && e->degenerate ? 1 : 0,
          e && e->odometry_filled ? 1 : 0, e ? e->disagreement_m : 0.0,
          e ? e->disagreement_rad * 180.0 / M_PI : 0.0, e ? e->score : 0.0, ref_score, elapsed,
          flag(icp_identity_ok), flag(icp_odometry_ok), flag(odometry_ok));
      csv << row;
    }
    prev = std::move(cur);
    prev_t = scan->time_s;
    prev_reference = reference;
    prev_odom = odom;
  }
  if (reference) s.final_error_m = (estimate.translation() - reference->translation()).norm();
  s.median_translation_error_m = Percentile(terr, 0.5);
  s.median_rotation_error_rad = Percentile(rerr, 0.5);
  s.median_ms = Percentile(ms, 0.5);
  s.p95_ms = Percentile(ms, 0.95);
  s.estimate_figures = est_at_scans.Figures();
  s.icp_odometry_figures = icp_at_scans.Figures();
  s.odometry_figures = odom_at_scans.Figures();
  const fs::path dir(out_dir);
  io::WriteFileAtomic((dir / "pairs.csv").string(), csv.str());
  io::WriteTum((dir / "trajectory.tum").string(), est_tum);
  io::WriteTum((dir / "odometry.tum").string(), odom_tum);
  if (!ref_tum.empty()) io::WriteTum((dir / "reference.tum").string(), ref_tum);
  io::WriteFileAtomic((dir / "summary.txt").string(), FormatSummary(s));
  return s;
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

}  // namespace

PairAlignment ComparePairAlignment(const std::vector<const Points2*>& scans,
                                   const std::vector<Pose2>& estimate,
                                   const std::vector<Pose2>& reference, double max_distance_m) {
  assert(scans.size() == estimate.size() && scans.size() == reference.size());
  PairAlignment a;
  std::vector<double> est, ref;
  for (size_t i = 1; i < scans.size(); ++i) {
    const NearestPoints prev(*scans[i - 1], max_distance_m);
    const Pose2 est_motion = Between(estimate[i - 1], estimate[i]);
    const Pose2 ref_motion = Between(reference[i - 1], reference[i]);
    const auto e = MedianResidual(prev, *scans[i], est_motion);
    const auto r = MedianResidual(prev, *scans[i], ref_motion);
    if (!e || !r) continue;
    ++a.pairs;
    est.push_back(*e);
    ref.push_back(*r);
    if (!WithinSuccess(Between(ref_motion, est_motion))) {
      ++a.misses;
      a.misses_estimate_tighter += *e < *r;
    }
  }
  a.median_estimate_m = Percentile(est, 0.5);
  a.median_reference_m = Percentile(ref, 0.5);
  return a;
}

}  // namespace omninav::egomotion
