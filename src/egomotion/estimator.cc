#include "omninav/egomotion/estimator.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

namespace omninav::egomotion {

OdometryUse ResolveOdometry(OdometryUse use, TrackingSite site) {
  if (use != OdometryUse::kAuto) return use;
  switch (site) {
    case TrackingSite::kRobot:
      return OdometryUse::kFuse;
    case TrackingSite::kLog:
      return OdometryUse::kFill;
    case TrackingSite::kScanToScanEvaluation:
      break;
  }
  return OdometryUse::kNone;
}

ScanFeatures ComputeFeatures(const LaserRecord& scan, const LrfConfig& lrf,
                             const EstimatorOptions& options) {
  ScanFeatures f;
  f.points = ScanToPoints(scan, lrf);
  f.sparse = ThinPoints(f.points, options.correlative);
  f.distinct = ExtractPointFeatures(scan, lrf, options.points);
  f.lines = ExtractLines(scan, lrf, options.lines);
  if (options.corner_points) {
    const Points2 corners = ExtractCorners(f.lines, options.corners);
    f.distinct.insert(f.distinct.end(), corners.begin(), corners.end());
  }
  f.grid = std::make_shared<const LikelihoodGrid>(f.points, options.correlative);
  f.target = std::make_shared<const LineTarget>(f.points, options.point_to_line.max_distance_m);
  return f;
}

namespace {

double Score(const ScanFeatures& prev, const ScanFeatures& cur, const Pose2& m) {
  return prev.grid ? prev.grid->Score(cur.sparse, m) : 0.0;
}

// `pose` with its translation moved by the share `w` towards `target` along the unit
// direction `v` (a direction the scans leave free), its heading kept.
Pose2 MovedAlong(const Pose2& pose, const Eigen::Vector2d& v, const Eigen::Vector2d& target,
                 double w) {
  const Eigen::Vector2d t = pose.translation() + w * v * v.dot(target - pose.translation());
  return Pose2(t.x(), t.y(), pose.theta);
}

// Sec. IV: the point features' two-pair search, the lines matched at its motion (or at the
// odometry's when the points find none), and eq. (11).
std::optional<EgoMotionEstimate> FromFeatures(const ScanFeatures& prev, const ScanFeatures& cur,
                                              const EstimatorOptions& options,
                                              const std::optional<Pose2>& odometry) {
  const auto m = MatchPoints(prev.distinct, cur.distinct, options.point_match);
  Points2 p, c;
  std::optional<double> rotation;
  Pose2 guess = odometry.value_or(Pose2());
  if (m) {
    for (const auto& [a, b] : m->pairs) {
      p.push_back(prev.distinct[a]);
      c.push_back(cur.distinct[b]);
    }
    rotation = m->prev_T_cur.theta;
    guess = m->prev_T_cur;
  }
  const auto pairs = MatchLines(prev.lines, cur.lines, guess, options.line_match);
  const auto est =
      EstimateCombined(p, c, rotation, prev.lines, cur.lines, pairs, options.degenerate_ratio);
  if (!est) return std::nullopt;
  EgoMotionEstimate e;
  e.prev_T_cur = est->prev_T_cur;
  e.source = "features";
  e.point_inliers = static_cast<int>(p.size());
  e.line_pairs = static_cast<int>(pairs.size());
  e.degenerate = est->degenerate;
  if (est->degenerate && odometry) {
    // The direction eq. (11) leaves free, from odometry.
    e.prev_T_cur = MovedAlong(est->prev_T_cur, est->free_direction, odometry->translation(), 1.0);
    e.odometry_filled = true;
  }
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

// The feature estimate: eq. (11)'s, or a line pair's when that aligns the scans better.
std::optional<EgoMotionEstimate> FeatureEstimate(const ScanFeatures& prev, const ScanFeatures& cur,
                                                 const EstimatorOptions& options,
                                                 const std::optional<Pose2>& odometry) {
  auto features = FromFeatures(prev, cur, options, odometry);
  if (features) features->score = Score(prev, cur, features->prev_T_cur);
  if (!options.line_pair_hypotheses) return features;
  for (const Pose2& h : LinePairHypotheses(prev.lines, cur.lines)) {
    const double score = Score(prev, cur, h);
    if (!features || score > features->score + 0.02) {
      EgoMotionEstimate e;
      e.prev_T_cur = h;
      e.source = "features (line pair)";
      e.line_pairs = 2;
      e.score = score;
      features = e;
    }
  }
  return features;
}

// A Kalman update of the odometry prediction by the scan estimate (covariance from the
// point-to-line refinement's J^T J): a direction the scans do not fix keeps odometry's value.
// std::nullopt when the two disagree beyond `gate_chi2` (the innovation's squared Mahalanobis
// distance, S^-1 = I_s - I_s (I_o + I_s)^-1 I_s, defined for a singular I_s): odometry is then
// not to be trusted (a stuck or slipping wheel).
std::optional<Pose2> Fuse(const Pose2& odometry, const Eigen::Matrix3d& odometry_cov,
                          const Pose2& scan, const Eigen::Matrix3d& scan_information,
                          double gate_chi2) {
  const Eigen::Matrix3d info_odom = odometry_cov.inverse();
  const Eigen::Matrix3d info = info_odom + scan_information;
  const Eigen::Vector3d innovation(scan.x - odometry.x, scan.y - odometry.y,
                                   NormalizeAngle(scan.theta - odometry.theta));
  const Eigen::Vector3d weighted = scan_information * innovation;
  const Eigen::Vector3d delta = info.ldlt().solve(weighted);  // the Kalman correction
  const double chi2 = innovation.dot(weighted - scan_information * delta);
  if (chi2 > gate_chi2) return std::nullopt;
  return Pose2(odometry.x + delta(0), odometry.y + delta(1),
               NormalizeAngle(odometry.theta + delta(2)));
}

// Per step: sigma_xy = floor * sigma_xy_min + sigma_xy_per_m * d, and likewise for theta.
Eigen::Matrix3d StepCovariance(const Pose2& step, const OdometryNoise& n, double floor) {
  const double d = step.translation().norm();
  const double sxy = floor * n.sigma_xy_min_m + n.sigma_xy_per_m * d;
  const double sth = floor * n.sigma_theta_min_rad + n.sigma_theta_per_rad * std::fabs(step.theta) +
                     n.sigma_theta_per_m * d;
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

// The scans' information over (x, y, theta), from the refinement's J^T J (`used` points); a
// translation direction they barely fix (a corridor) is degenerate, and its information -
// noise on nearly parallel normals - is dropped, so that a fusion takes odometry's value
// there.
Eigen::Matrix3d ScanInformation(const Eigen::Matrix3d& hessian, const TranslationFix& fix, int used,
                                const EstimatorOptions& options, bool* degenerate) {
  *degenerate = false;
  if (used <= 0) return Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d information = hessian / (options.scan_sigma_m * options.scan_sigma_m);
  if (!fix.Degenerate(options.degenerate_ratio)) return information;
  *degenerate = true;
  return WithoutDirection(information, fix.weak_direction);
}

// An estimate on its way through the hybrid's stages: the motion, its score, how it was
// found, and the refinement's J^T J over the points it used (none: 0).
struct Candidate {
  Pose2 pose;
  double score = 0.0;
  std::string source;
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  int used = 0;
};

// The features' estimate, or odometry where they found none.
std::optional<EgoMotionEstimate> FeaturesOrOdometry(const ScanFeatures& prev,
                                                    const ScanFeatures& cur,
                                                    std::optional<EgoMotionEstimate> features,
                                                    const std::optional<Pose2>& odometry) {
  if (features || !odometry) return features;
  EgoMotionEstimate e;
  e.prev_T_cur = *odometry;
  e.source = "odometry";
  e.odometry_filled = true;
  e.score = Score(prev, cur, e.prev_T_cur);
  return e;
}

EgoMotionEstimate IcpAlone(const ScanFeatures& prev, const ScanFeatures& cur, const Pose2& centre,
                           const EstimatorOptions& options) {
  EgoMotionEstimate e;
  e.prev_T_cur = IcpAlign(prev.points, cur.points, centre, options.icp_alone).prev_T_cur;
  e.source = "icp";
  e.score = Score(prev, cur, e.prev_T_cur);
  return e;
}

// The hybrid's start: the features' alignment, unless the correlative search finds anything
// better within the window (round odometry when fused, else round no motion).
Candidate SearchStart(const ScanFeatures& prev, const ScanFeatures& cur,
                      const std::optional<EgoMotionEstimate>& features,
                      const std::optional<Pose2>& odometry, const EstimatorOptions& options,
                      bool* searched, long* nodes) {
  const Pose2 centre = odometry.value_or(Pose2());
  Candidate start;
  start.pose = features ? features->prev_T_cur : centre;
  start.source = features ? features->source : "no features";
  start.score = features ? features->score : Score(prev, cur, centre);
  *searched = false;
  if (!prev.grid || !options.correlative_search || start.score >= options.search_skip_score) {
    return start;
  }
  const double window_m = odometry ? options.odometry_window_m : options.correlative.window_m;
  const double window_rad = odometry ? options.odometry_window_rad : options.correlative.window_rad;
  if (const auto search =
          CorrelativeMatch(*prev.grid, cur.sparse, centre, start.score, window_m, window_rad)) {
    start.pose = search->prev_T_cur;
    start.score = Score(prev, cur, start.pose);
    start.source = "correlative";
    *searched = true;
    *nodes = search->nodes;
  }
  return start;
}

// From the start: the ICP cross-check on the current scan's thinned points (it starts near
// the answer), then the point-to-line refinement on them all (point-to-point ICP
// over-rotates on sampled walls).
Candidate Refine(const ScanFeatures& prev, const ScanFeatures& cur, const Candidate& start,
                 const EstimatorOptions& options) {
  const IcpResult icp = IcpAlign(prev.points, cur.sparse, start.pose, options.icp);
  Candidate r;
  r.pose = RefinePointToLine(*prev.target, cur.points, icp.prev_T_cur, options.point_to_line,
                             &r.hessian, &r.used);
  r.score = Score(prev, cur, r.pose);
  r.source = "icp from " + start.source;
  if (r.score >= start.score - 0.05) return r;
  // ICP slid off what the search found (the lattice's score is within a cell of the truth's,
  // so only a clear drop counts): refine the start itself, or keep it.
  Candidate again;
  again.pose = RefinePointToLine(*prev.target, cur.points, start.pose, options.point_to_line,
                                 &again.hessian, &again.used);
  again.score = Score(prev, cur, again.pose);
  again.source = start.source + " (icp slid off)";
  if (again.score >= start.score - 0.05) return again;
  Candidate kept = start;
  kept.hessian.setZero();
  kept.used = 0;
  return kept;
}

// The features against the refined estimate: where they disagree, the better-scoring one.
void CrossCheck(const EgoMotionEstimate& features, const EstimatorOptions& options,
                EgoMotionEstimate* e, Candidate* c) {
  const Pose2 d = Between(features.prev_T_cur, c->pose);
  e->disagreement_m = d.translation().norm();
  e->disagreement_rad = std::fabs(d.theta);
  if (!Disagrees(*e, options)) return;
  if (features.score > c->score) {
    c->pose = features.prev_T_cur;
    c->score = features.score;
    c->source = features.source + " (icp disagreed)";
    c->hessian.setZero();
    c->used = 0;
  } else {
    c->source += " (features disagreed)";
  }
}

// Odometry fused with the scans' estimate by their information, unless the gate rejects it.
void FuseOdometry(const ScanFeatures& prev, const ScanFeatures& cur, const Pose2& odometry,
                  const Eigen::Matrix3d& information, const EstimatorOptions& options,
                  EgoMotionEstimate* e, Candidate* c) {
  const auto fused = Fuse(odometry, OdometryCovariance(odometry, options.odometry_noise), c->pose,
                          information, options.odometry_gate_chi2);
  if (!fused) {
    e->odometry_rejected = true;
    c->source += " (odometry rejected)";
    return;
  }
  c->pose = *fused;
  c->source += " + odometry";
  e->odometry_filled = e->degenerate;
  c->score = Score(prev, cur, c->pose);
}

// OdometryUse::kFill: along the direction the scans fix least (`hessian`'s weak
// eigenvector) the estimate's translation and odometry's are weighed by their information
// there - the scans' little (a corridor's end wall far away, a door) against odometry's -
// and nothing else of odometry is taken.
void FillFreeDirection(const ScanFeatures& prev, const ScanFeatures& cur, const Pose2& odometry,
                       const TranslationFix& fix, const EstimatorOptions& options,
                       EgoMotionEstimate* e, Candidate* c) {
  const Eigen::Vector2d& v = fix.weak_direction;
  const double scans = std::max(0.0, fix.weak) / (options.scan_sigma_m * options.scan_sigma_m);
  const Eigen::Matrix2d odometry_cov =
      OdometryCovariance(odometry, options.odometry_noise).topLeftCorner<2, 2>();
  const double odo = 1.0 / std::max(1e-12, v.dot(odometry_cov * v));
  c->pose = MovedAlong(c->pose, v, odometry.translation(), odo / (odo + scans));
  c->source += " + odometry along the free direction";
  c->score = Score(prev, cur, c->pose);
  e->odometry_filled = true;
}

// The hybrid: the start (features or search), refined, cross-checked with the features,
// its information, and odometry fused (or, `fill`, taken along a free direction).
EgoMotionEstimate HybridEstimate(const ScanFeatures& prev, const ScanFeatures& cur,
                                 const std::optional<EgoMotionEstimate>& features,
                                 const std::optional<Pose2>& odometry,
                                 const std::optional<Pose2>& fill,
                                 const EstimatorOptions& options) {
  EgoMotionEstimate e = features.value_or(EgoMotionEstimate{});
  bool searched = false;  // the search overruled the features
  const Candidate start =
      SearchStart(prev, cur, features, odometry, options, &searched, &e.search_nodes);
  Candidate c = Refine(prev, cur, start, options);
  if (features) CrossCheck(*features, options, &e, &c);
  bool degenerate = false;
  TranslationFix fix(c.hessian);
  Eigen::Matrix3d information = ScanInformation(c.hessian, fix, c.used, options, &degenerate);
  e.degenerate = e.degenerate || degenerate;
  // Along a direction the scans leave free the search's best is the score's noise (a
  // corridor's sampling pattern: tenths of a metre a scan); with the scans alone, the
  // refinement starts from the features' estimate instead, so that what little the scans say
  // there (an end wall far down the corridor) decides, and its information is the one kept.
  if (degenerate && searched && features && !odometry && options.degenerate_search_from_features) {
    c.pose = RefinePointToLine(*prev.target, cur.points, features->prev_T_cur,
                               options.point_to_line, &c.hessian, &c.used);
    c.score = Score(prev, cur, c.pose);
    c.source = "refined from " + features->source + " (the search was degenerate)";
    fix = TranslationFix(c.hessian);
    information = ScanInformation(c.hessian, fix, c.used, options, &degenerate);
  }
  if (odometry && c.used > 0) FuseOdometry(prev, cur, *odometry, information, options, &e, &c);
  if (fill && degenerate && c.used > 0) FillFreeDirection(prev, cur, *fill, fix, options, &e, &c);
  e.prev_T_cur = c.pose;
  e.score = c.score;
  e.source = c.source;
  // An estimate in doubt says nothing the pose's covariance may count on.
  if (!Disagrees(e, options)) e.information = information;
  return e;
}

}  // namespace

Eigen::Matrix3d OdometryCovariance(const Pose2& step, const OdometryNoise& n) {
  return StepCovariance(step, n, 1.0);
}

Eigen::Matrix3d OdometryDrift(const Pose2& step, const OdometryNoise& n) {
  return StepCovariance(step, n, 0.0);
}

bool Disagrees(const EgoMotionEstimate& e, const EstimatorOptions& options) {
  return e.disagreement_m > options.disagreement_m || e.disagreement_rad > options.disagreement_rad;
}

std::optional<EgoMotionEstimate> EstimateMotion(const ScanFeatures& prev, const ScanFeatures& cur,
                                                const EstimatorOptions& options,
                                                const std::optional<Pose2>& odometry_in) {
  const std::optional<Pose2> odometry =
      options.odometry == OdometryUse::kFuse ? odometry_in : std::nullopt;
  // kFill: the scans decide, odometry only what they leave free (the features' eq. (11)
  // and the hybrid's refinement alike).
  const std::optional<Pose2> fill =
      options.odometry == OdometryUse::kFill ? odometry_in : std::nullopt;
  if (options.method == Method::kIcp)
    return IcpAlone(prev, cur, odometry.value_or(Pose2()), options);
  const std::optional<Pose2> given = odometry ? odometry : fill;
  const std::optional<EgoMotionEstimate> features = FeatureEstimate(prev, cur, options, given);
  if (options.method == Method::kFeatures) return FeaturesOrOdometry(prev, cur, features, given);
  return HybridEstimate(prev, cur, features, odometry, fill, options);
}

}  // namespace omninav::egomotion
