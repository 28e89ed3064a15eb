#include "omninav/egomotion/line_features.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "omninav/egomotion/scan_features.h"

namespace omninav::egomotion {
namespace {

// Total least squares: the line through the centroid along the principal direction.
LineFeature FitLine(const Points2& pts) {
  LineFeature line;
  line.points = pts;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d normal = es.eigenvectors().col(0);  // smallest eigenvalue
  line.phi = std::atan2(normal.y(), normal.x());
  line.rho = c.dot(normal);
  if (line.rho < 0.0) {
    line.rho = -line.rho;
    line.phi = NormalizeAngle(line.phi + M_PI);
  }
  line.center = c;
  line.first = pts.front();
  line.last = pts.back();
  line.rms_m = std::sqrt(std::max(0.0, es.eigenvalues()(0)) / pts.size());
  return line;
}

Eigen::Vector2d Normal(double phi) { return {std::cos(phi), std::sin(phi)}; }

// Direction of a line as an angle in [0, pi): lines have no sense.
double LineDirection(double phi) {
  double d = std::fmod(phi + M_PI / 2.0, M_PI);
  if (d < 0) d += M_PI;
  return d;
}

double DirectionDifference(double a, double b) {
  double d = std::fmod(a - b, M_PI);
  if (d > M_PI / 2) d -= M_PI;
  if (d < -M_PI / 2) d += M_PI;
  return d;
}

}  // namespace

std::vector<LineFeature> ExtractLines(const LaserRecord& scan, const LrfConfig& lrf,
                                      const LineOptions& options) {
  std::vector<int> beams;
  const Points2 pts = ScanToPoints(scan, lrf, &beams);
  const int n = static_cast<int>(pts.size());
  const int k = options.k;
  // Breaks: a missing return or a range jump between consecutive points.
  std::vector<char> joined(n, 0);  // joined[i]: i and i+1 are neighbours on one surface
  for (int i = 0; i + 1 < n; ++i) {
    const double r = scan.ranges_m[beams[i]];
    joined[i] = beams[i + 1] == beams[i] + 1 && std::fabs(scan.ranges_m[beams[i + 1]] - r) <=
                                                    options.jump_m + options.jump_per_m * r;
  }
  auto connected = [&](int a, int b) {
    for (int i = a; i < b; ++i)
      if (!joined[i]) return false;
    return true;
  };
  // k-curvature candidates.
  const double cos_limit = std::cos((180.0 - options.straight_deg) * M_PI / 180.0);
  std::vector<char> candidate(n, 0);
  for (int i = k; i + k < n; ++i) {
    if (!connected(i - k, i + k)) continue;
    const Eigen::Vector2d a = (pts[i - k] - pts[i]).normalized();
    const Eigen::Vector2d b = (pts[i + k] - pts[i]).normalized();
    candidate[i] = a.dot(b) <= cos_limit;  // the angle is near 180 degrees
  }
  // Runs of candidates, extended by k on both sides, verified by the fit.
  std::vector<LineFeature> lines;
  for (int i = 0; i < n;) {
    if (!candidate[i]) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < n && candidate[j + 1]) ++j;
    const int first = std::max(0, i - k);
    const int last = std::min(n - 1, j + k);
    i = j + 1;
    if (last - first + 1 < options.min_points) continue;
    Points2 run(pts.begin() + first, pts.begin() + last + 1);
    LineFeature line = FitLine(run);
    // The k points added at each end may turn a corner: drop end points off the line.
    auto off = [&](const Eigen::Vector2d& p) {
      const double tol = std::max(3.0 * line.rms_m, 1e-4);
      return std::fabs(Normal(line.phi).dot(p) - line.rho) > tol;
    };
    while (static_cast<int>(run.size()) > options.min_points &&
           (off(run.front()) || off(run.back()))) {
      if (off(run.front())) run.erase(run.begin());
      if (off(run.back())) run.pop_back();
      line = FitLine(run);
    }
    if ((line.last - line.first).norm() < options.min_length_m || line.rms_m > options.max_rms_m) {
      continue;
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

Points2 ExtractCorners(const std::vector<LineFeature>& lines, const CornerOptions& options) {
  Points2 corners;
  const double min_angle = options.min_angle_deg * M_PI / 180.0;
  for (size_t i = 0; i + 1 < lines.size(); ++i) {
    const LineFeature& a = lines[i];
    const LineFeature& b = lines[i + 1];
    if ((a.last - b.first).norm() > options.max_gap_m) continue;
    const double angle = std::fabs(DirectionDifference(LineDirection(a.phi), LineDirection(b.phi)));
    if (angle < min_angle) continue;
    // n_a . x = rho_a and n_b . x = rho_b.
    Eigen::Matrix2d A;
    A.row(0) = Normal(a.phi).transpose();
    A.row(1) = Normal(b.phi).transpose();
    const Eigen::Vector2d x = A.inverse() * Eigen::Vector2d(a.rho, b.rho);
    if ((x - a.last).norm() > options.max_reach_m || (x - b.first).norm() > options.max_reach_m) {
      continue;
    }
    corners.push_back(x);
  }
  return corners;
}

std::vector<std::pair<int, int>> MatchLines(const std::vector<LineFeature>& prev,
                                            const std::vector<LineFeature>& cur, const Pose2& guess,
                                            const LineMatchOptions& options) {
  std::vector<std::pair<int, int>> pairs;
  std::vector<char> used(prev.size(), 0);
  const double max_dir = options.max_direction_deg * M_PI / 180.0;
  for (size_t j = 0; j < cur.size(); ++j) {
    const Eigen::Vector2d c = guess * cur[j].center;
    const double dir = LineDirection(cur[j].phi + guess.theta);
    int best = -1;
    double best_d = options.max_center_distance_m;
    for (size_t i = 0; i < prev.size(); ++i) {
      if (used[i]) continue;
      if (std::fabs(DirectionDifference(LineDirection(prev[i].phi), dir)) > max_dir) continue;
      const double d = (prev[i].center - c).norm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    if (best >= 0) {
      used[best] = 1;
      pairs.emplace_back(best, static_cast<int>(j));
    }
  }
  return pairs;
}

double SumSquares(const Points2& prev_points, const Points2& cur_points,
                  const std::vector<LineFeature>& prev_lines,
                  const std::vector<LineFeature>& cur_lines,
                  const std::vector<std::pair<int, int>>& line_pairs, const Pose2& m) {
  double s = 0.0;
  for (size_t i = 0; i < std::min(prev_points.size(), cur_points.size()); ++i) {
    s += (prev_points[i] - m * cur_points[i]).squaredNorm();  // eq. (4)-(5)
  }
  for (const auto& [i, j] : line_pairs) {
    const Eigen::Vector2d nrm = Normal(prev_lines[i].phi);
    for (const auto& p : cur_lines[j].points) {
      const double e = nrm.dot(m * p) - prev_lines[i].rho;  // eq. (9)
      s += e * e;
    }
  }
  return s;
}

std::optional<CombinedEstimate> EstimateCombined(const Points2& prev_points,
                                                 const Points2& cur_points,
                                                 const std::optional<double>& point_rotation,
                                                 const std::vector<LineFeature>& prev_lines,
                                                 const std::vector<LineFeature>& cur_lines,
                                                 const std::vector<std::pair<int, int>>& line_pairs,
                                                 double degenerate_ratio) {
  const size_t np = std::min(prev_points.size(), cur_points.size());
  // Step 1: the rotation, a weighted mean (weights: LRF points behind each estimate).
  double weight = 0.0;
  double sum = 0.0;
  double ref = point_rotation.value_or(0.0);
  bool have_ref = point_rotation.has_value();
  if (point_rotation && np >= 2) {
    weight += static_cast<double>(np);
    sum += static_cast<double>(np) * *point_rotation;
  }
  for (const auto& [i, j] : line_pairs) {
    double d =
        DirectionDifference(LineDirection(prev_lines[i].phi), LineDirection(cur_lines[j].phi));
    if (!have_ref) {
      ref = d;
      have_ref = true;
    }
    d = ref + DirectionDifference(d, ref);  // near the reference, not pi away
    const double w = static_cast<double>(cur_lines[j].points.size());
    weight += w;
    sum += w * d;
  }
  if (weight <= 0.0) return std::nullopt;
  const double theta = NormalizeAngle(sum / weight);
  // Step 2: the translation minimising eq. (11) for that rotation: A t = b.
  const Pose2 rot(0.0, 0.0, theta);
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < np; ++i) {
    A += Eigen::Matrix2d::Identity();
    b += prev_points[i] - rot * cur_points[i];
  }
  for (const auto& [i, j] : line_pairs) {
    const Eigen::Vector2d nrm = Normal(prev_lines[i].phi);
    for (const auto& p : cur_lines[j].points) {
      A += nrm * nrm.transpose();
      b += nrm * (prev_lines[i].rho - nrm.dot(rot * p));
    }
  }
  CombinedEstimate est;
  est.normal = A;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(A);
  const double lo = es.eigenvalues()(0);
  const double hi = es.eigenvalues()(1);
  if (hi <= 0.0) return std::nullopt;
  Eigen::Vector2d t;
  if (lo < degenerate_ratio * hi) {
    // Only the well-determined direction is solved; the other is left at zero motion.
    est.degenerate = true;
    est.free_direction = es.eigenvectors().col(0);
    const Eigen::Vector2d v = es.eigenvectors().col(1);
    t = v * (v.dot(b) / hi);
  } else {
    t = A.ldlt().solve(b);
  }
  est.prev_T_cur = Pose2(t.x(), t.y(), theta);
  return est;
}

}  // namespace omninav::egomotion
