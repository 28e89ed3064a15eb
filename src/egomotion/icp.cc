#include "omninav/egomotion/icp.h"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>
#include <vector>

#include "exhaustive_search.h"
#include "nearest_points.h"

namespace omninav::egomotion {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr ToCloud(const Points2& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

}  // namespace

IcpResult IcpAlign(const Points2& prev, const Points2& cur, const Pose2& initial,
                   const IcpOptions& options) {
  IcpResult result;
  result.prev_T_cur = initial;
  if (prev.size() < 3 || cur.size() < 3) return result;
  // Too few correspondences is an answer here (the result keeps the start), not a warning.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setTransformationEstimation(
      pcl::make_shared<
          pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>>());
  icp.setSearchMethodTarget(pcl::make_shared<ExhaustiveSearch>());
  icp.setInputSource(ToCloud(cur));
  icp.setInputTarget(ToCloud(prev));
  icp.setMaxCorrespondenceDistance(options.max_correspondence_m);
  icp.setMaximumIterations(options.max_iterations);
  icp.setTransformationEpsilon(options.transformation_epsilon);
  Eigen::Matrix4f guess = Eigen::Matrix4f::Identity();
  const float c = static_cast<float>(std::cos(initial.theta));
  const float s = static_cast<float>(std::sin(initial.theta));
  guess(0, 0) = c;
  guess(0, 1) = -s;
  guess(1, 0) = s;
  guess(1, 1) = c;
  guess(0, 3) = static_cast<float>(initial.x);
  guess(1, 3) = static_cast<float>(initial.y);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned, guess);
  result.converged = icp.hasConverged();
  result.fitness = icp.getFitnessScore(options.max_correspondence_m);
  const Eigen::Matrix4f t = icp.getFinalTransformation();
  result.prev_T_cur = Pose2(t(0, 3), t(1, 3), std::atan2(t(1, 0), t(0, 0)));
  return result;
}

void LineNormals(const Points2& points, std::vector<Eigen::Vector2d>* normals,
                 std::vector<char>* has_normal, const std::vector<double>& ranges_m) {
  const Points2& prev = points;
  const size_t n = prev.size();
  normals->assign(n, Eigen::Vector2d::Zero());
  has_normal->assign(n, 0);
  constexpr int kNeighbours = 5;
  for (size_t i = 0; i < n; ++i) {
    const double range = ranges_m.size() == n ? ranges_m[i] : prev[i].norm();
    const double radius = 0.15 + 0.06 * range;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int count = 0;
    const size_t lo = i >= kNeighbours ? i - kNeighbours : 0;
    const size_t hi = std::min(n - 1, i + kNeighbours);
    for (size_t j = lo; j <= hi; ++j) {
      if ((prev[j] - prev[i]).norm() > radius) continue;
      mean += prev[j];
      ++count;
    }
    if (count < 3) continue;
    mean /= count;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (size_t j = lo; j <= hi; ++j) {
      if ((prev[j] - prev[i]).norm() > radius) continue;
      cov += (prev[j] - mean) * (prev[j] - mean).transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    if (es.eigenvalues()(0) > 0.05 * es.eigenvalues()(1)) continue;  // a corner or clutter
    (*normals)[i] = es.eigenvectors().col(0);
    if (ranges_m.empty() && (*normals)[i].dot(prev[i]) > 0.0) (*normals)[i] = -(*normals)[i];
    (*has_normal)[i] = 1;
  }
}

LineTarget::LineTarget(Points2 points, double max_distance_m, const std::vector<double>& ranges_m)
    : points_(std::move(points)), max_distance_m_(max_distance_m), oriented_(ranges_m.empty()) {
  LineNormals(points_, &normals_, &has_normal_, ranges_m);
  nearest_ = std::make_unique<NearestPoints>(points_, max_distance_m_);
}

LineTarget::LineTarget(Points2 points, std::vector<Eigen::Vector2d> normals,
                       std::vector<char> has_normal, double max_distance_m, bool oriented)
    : points_(std::move(points)),
      max_distance_m_(max_distance_m),
      normals_(std::move(normals)),
      has_normal_(std::move(has_normal)),
      oriented_(oriented) {
  assert(normals_.size() == points_.size() && has_normal_.size() == points_.size());
  nearest_ = std::make_unique<NearestPoints>(points_, max_distance_m_);
}

LineTarget::~LineTarget() = default;

int LineTarget::Nearest(const Eigen::Vector2d& q, double* d2) const {
  return nearest_->Nearest(q, d2);
}

Pose2 RefinePointToLine(const Points2& prev, const Points2& cur, const Pose2& start,
                        const PointToLineOptions& options, Eigen::Matrix3d* hessian,
                        int* used_out) {
  return RefinePointToLine(LineTarget(prev, options.max_distance_m), cur, start, options, hessian,
                           used_out);
}

Pose2 RefinePointToLine(const LineTarget& target, const Points2& cur, const Pose2& start,
                        const PointToLineOptions& options, Eigen::Matrix3d* hessian,
                        int* used_out) {
  const Points2& prev = target.points_;
  const auto& normals = target.normals_;
  const auto& has_normal = target.has_normal_;
  const NearestPoints& nearest = *target.nearest_;
  Pose2 m = start;
  if (hessian) hessian->setZero();
  if (used_out) *used_out = 0;
  for (int it = 0; it < options.iterations; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    int used = 0;
    const double c = std::cos(m.theta), s = std::sin(m.theta);
    const Eigen::Matrix2d R = m.rotation();
    const Eigen::Vector2d t = m.translation();
    // Of an oriented target, only the surfaces facing the current sensor (at t) are candidates.
    const auto faces_sensor = [&](int j) {
      return !has_normal[j] || normals[j].dot(t - prev[j]) >= 0.0;
    };
    for (const auto& p : cur) {
      const Eigen::Vector2d q = R * p + t;
      const int best =
          target.oriented_ ? nearest.Nearest(q, nullptr, faces_sensor) : nearest.Nearest(q);
      if (best < 0 || !has_normal[best]) continue;
      const Eigen::Vector2d& nr = normals[best];
      const double r = nr.dot(q - prev[best]);
      // d q / d theta = R' p.
      const Eigen::Vector2d dq(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
      const Eigen::Vector3d J(nr.x(), nr.y(), nr.dot(dq));
      const double w = 1.0 / (1.0 + (r / options.cauchy_m) * (r / options.cauchy_m));
      A += w * J * J.transpose();
      b -= w * J * r;
      ++used;
    }
    if (used < 6) break;
    if (hessian) *hessian = A;
    if (used_out) *used_out = used;
    // A little damping keeps a direction the scans do not fix (a corridor) from running off.
    const Eigen::Matrix3d damped = A + 1e-4 * A.trace() * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d delta = damped.ldlt().solve(b);
    if (!delta.allFinite()) break;
    m = Pose2(m.x + delta(0), m.y + delta(1), NormalizeAngle(m.theta + delta(2)));
    if (delta.head<2>().norm() < 1e-6 && std::fabs(delta(2)) < 1e-7) break;
  }
  return m;
}

}  // namespace omninav::egomotion
