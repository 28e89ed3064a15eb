#include "omninav/egomotion/estimator.h"

#include <Eigen/LU>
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

// Motions proposed by pairs of non-parallel lines (beyond the paper, for steps too large for
// the centre-distance matching of lines): two lines of the previous scan and two of the
// current one with the same angle between them fix the rotation (up to the lines' sense) and,
// through their equations, the translation.
std::vector<Pose2> LinePairHypotheses(const std::vector<LineFeature>& prev,
                                      const std::vector<LineFeature>& cur) {
  std::vector<Pose2> out;
  auto direction = [](const LineFeature& l) { return l.phi + M_PI / 2.0; };
  auto angle_between = [&](const LineFeature& a, const LineFeature& b) {
    double d = std::fmod(std::fabs(direction(a) - direction(b)), M_PI);
    return std::min(d, M_PI - d);  // in [0, pi/2]
  };
  const double min_angle = 20.0 * M_PI / 180.0;
  const double tolerance = 5.0 * M_PI / 180.0;
  for (size_t a = 0; a < prev.size(); ++a) {
    for (size_t b = a + 1; b < prev.size(); ++b) {
      const double ab = angle_between(prev[a], prev[b]);
      if (ab < min_angle) continue;
      for (size_t c = 0; c < cur.size(); ++c) {
        for (size_t d = 0; d < cur.size(); ++d) {
          if (c == d || std::fabs(angle_between(cur[c], cur[d]) - ab) > tolerance) continue;
          for (double flip : {0.0, M_PI}) {
            const double theta = NormalizeAngle(prev[a].phi - cur[c].phi + flip);
            // n_a . t = rho_a - (n_a . R n_c) rho_c, and the same for (b, d).
            Eigen::Matrix2d A;
            Eigen::Vector2d rhs;
            const LineFeature* pl[2] = {&prev[a], &prev[b]};
            const LineFeature* cl[2] = {&cur[c], &cur[d]};
            for (int k = 0; k < 2; ++k) {
              const Eigen::Vector2d n(std::cos(pl[k]->phi), std::sin(pl[k]->phi));
              const Eigen::Vector2d nc(std::cos(cl[k]->phi + theta), std::sin(cl[k]->phi + theta));
              A.row(k) = n.transpose();
              rhs(k) = pl[k]->rho - n.dot(nc) * cl[k]->rho;
            }
            if (std::fabs(A.determinant()) < 1e-3) continue;
            const Eigen::Vector2d t = A.inverse() * rhs;
            if (t.norm() > 3.0) continue;
            out.emplace_back(t.x(), t.y(), theta);
          }
        }
      }
    }
  }
  return out;
}

}  // namespace

std::optional<EgoMotionEstimate> EstimateMotion(const ScanFeatures& prev, const ScanFeatures& cur,
                                                const EstimatorOptions& options) {
  std::optional<EgoMotionEstimate> features;
  if (options.method != Method::kIcp) {
    features = FromFeatures(prev, cur, options);
    if (options.line_pair_hypotheses) {
      // Keep the hypothesis - eq. (11)'s, or one from a pair of lines - that brings most of
      // the current scan onto the previous one.
      double best_share = -1.0;
      if (features) {
        AlignmentScore(prev.points, cur.points, features->prev_T_cur, options.score_cutoff_m,
                       &best_share);
      }
      for (const Pose2& h : LinePairHypotheses(prev.lines, cur.lines)) {
        double share = 0.0;
        AlignmentScore(prev.points, cur.points, h, options.score_cutoff_m, &share);
        if (share > best_share + 0.05) {
          best_share = share;
          EgoMotionEstimate e;
          e.prev_T_cur = h;
          e.source = "features (line pair)";
          e.line_pairs = 2;
          features = e;
        }
      }
    }
  }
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
    e.prev_T_cur = options.method == Method::kHybrid
                       ? RefinePointToLine(prev.points, cur.points, icp.prev_T_cur)
                       : icp.prev_T_cur;
    e.source = "icp";
    e.score = AlignmentScore(prev.points, cur.points, e.prev_T_cur, options.score_cutoff_m);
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
    // Point-to-point ICP over-rotates on sampled walls: the final refinement is point-to-line.
    e.prev_T_cur = RefinePointToLine(prev.points, cur.points, icp.prev_T_cur);
    e.source = disagree ? "icp (features disagreed)" : "icp from features";
    e.score = AlignmentScore(prev.points, cur.points, e.prev_T_cur, options.score_cutoff_m);
  } else {
    e.source = "features (icp disagreed)";
    e.score = feature_score;
  }
  return e;
}

}  // namespace omninav::egomotion
