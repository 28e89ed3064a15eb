#include "omninav/egomotion/estimator.h"

#include <cmath>

namespace omninav::egomotion {

ScanFeatures ComputeFeatures(const LaserRecord& scan, const LrfConfig& lrf,
                             const EstimatorOptions& options) {
  return {ScanToPoints(scan, lrf), ExtractPointFeatures(scan, lrf, options.points),
          ExtractLines(scan, lrf, options.lines)};
}

double AlignmentScore(const Points2& prev, const Points2& cur, const Pose2& m, double cutoff_m,
                      double* inlier_share) {
  const double c2 = cutoff_m * cutoff_m;
  double sum = 0.0;
  int n = 0;
  for (const auto& p : cur) {
    const Eigen::Vector2d q = m * p;
    double best = c2;
    for (const auto& r : prev) best = std::min(best, (r - q).squaredNorm());
    if (best < c2) {
      sum += best;
      ++n;
    }
  }
  if (inlier_share) *inlier_share = cur.empty() ? 0.0 : static_cast<double>(n) / cur.size();
  return n ? sum / n : c2;
}

namespace {

std::optional<EgoMotionEstimate> FromFeatures(const ScanFeatures& prev, const ScanFeatures& cur,
                                              const EstimatorOptions& options) {
  const auto m = MatchPoints(prev.distinct, cur.distinct, options.point_match);
  Points2 p, c;
  std::optional<double> rotation;
  Pose2 guess;
  if (m) {
    for (const auto& [a, b] : m->pairs) {
      p.push_back(prev.distinct[a]);
      c.push_back(cur.distinct[b]);
    }
    rotation = m->prev_T_cur.theta;
    guess = m->prev_T_cur;
  }
  const auto pairs = MatchLines(prev.lines, cur.lines, guess, options.line_match);
  const auto est = EstimateCombined(p, c, rotation, prev.lines, cur.lines, pairs);
  if (!est) return std::nullopt;
  EgoMotionEstimate e;
  e.prev_T_cur = est->prev_T_cur;
  e.source = "features";
  e.point_inliers = static_cast<int>(p.size());
  e.line_pairs = static_cast<int>(pairs.size());
  e.degenerate = est->degenerate;
  return e;
}

}  // namespace

std::optional<EgoMotionEstimate> EstimateMotion(const ScanFeatures& prev, const ScanFeatures& cur,
                                                const EstimatorOptions& options) {
  std::optional<EgoMotionEstimate> features;
  if (options.method != Method::kIcp) features = FromFeatures(prev, cur, options);
  if (options.method == Method::kFeatures) {
    if (features) {
      features->score =
          AlignmentScore(prev.points, cur.points, features->prev_T_cur, options.score_cutoff_m);
    }
    return features;
  }
  const Pose2 start = features ? features->prev_T_cur : Pose2();
  const IcpResult icp = IcpAlign(prev.points, cur.points, start, options.icp);
  EgoMotionEstimate e = features.value_or(EgoMotionEstimate{});
  const double icp_score =
      AlignmentScore(prev.points, cur.points, icp.prev_T_cur, options.score_cutoff_m);
  if (!features) {
    e.prev_T_cur = icp.prev_T_cur;
    e.source = "icp";
    e.score = icp_score;
    return e;
  }
  const Pose2 d = Between(features->prev_T_cur, icp.prev_T_cur);
  e.disagreement_m = d.translation().norm();
  e.disagreement_rad = std::fabs(d.theta);
  const double feature_score =
      AlignmentScore(prev.points, cur.points, features->prev_T_cur, options.score_cutoff_m);
  const bool disagree =
      e.disagreement_m > options.disagreement_m || e.disagreement_rad > options.disagreement_rad;
  // ICP refines the feature estimate; where they disagree, the better aligned one is kept.
  if (!disagree || icp_score <= feature_score) {
    e.prev_T_cur = icp.prev_T_cur;
    e.source = disagree ? "icp (features disagreed)" : "icp from features";
    e.score = icp_score;
  } else {
    e.source = "features (icp disagreed)";
    e.score = feature_score;
  }
  return e;
}

}  // namespace omninav::egomotion
