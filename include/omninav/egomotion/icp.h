#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/egomotion/point_alignment.h"

namespace omninav::egomotion {

// IcpOptions, PointToLineOptions: core/options.h (configuration egomotion.estimator.icp,
// .icp_alone, .point_to_line).
struct IcpResult {
  Pose2 prev_T_cur;
  bool converged = false;
  double fitness = 0.0;  // PCL's mean squared distance of the correspondences (m^2)
};

// PCL's IterativeClosestPoint with a 2D transformation estimate (TransformationEstimation2D)
// on raw scan points, from `initial` (prev_T_cur).
IcpResult IcpAlign(const Points2& prev, const Points2& cur, const Pose2& initial,
                   const IcpOptions& options = {});

class NearestPoints;

// The normals LineTarget gives its points (below), without the index: for points in scan
// order, `has_normal[i]` false where the neighbourhood is not straight. Without `ranges_m` the
// points are one scan in its own frame, and each normal faces the sensor (the origin): the
// side of the surface that scan saw.
void LineNormals(const Points2& points, std::vector<Eigen::Vector2d>* normals,
                 std::vector<char>* has_normal, const std::vector<double>& ranges_m = {});

// What a point-to-line refinement aligns to: the points, the normal of each one whose
// neighbourhood is straight, and a nearest-point index. Built once per scan (or local map)
// and used by every refinement against it.
//
// Normals: the principal direction of a point's neighbours in scan order within a radius
// that grows with the range (a far wall, such as a corridor's end, fixes the motion along
// it; near a wall the points are so dense that range noise would tilt a normal taken from
// the two next neighbours). Points without a straight neighbourhood get none.
//
// Oriented targets (one scan in its own frame, or `oriented` normals given) know which side of
// each surface was seen: a refinement pairs a point with a target line only when the current
// sensor is on that side too. The two faces of a thin wall (one seen through a door, the other
// from the corridor, 10 cm apart) are then not taken for one another.
class LineTarget {
 public:
  // `points` in scan order (several scans: one after the other), in the target's frame;
  // `ranges_m` each point's distance from the sensor that saw it (default: its norm, for a
  // scan in its own frame).
  LineTarget(Points2 points, double max_distance_m, const std::vector<double>& ranges_m = {});
  // From points with their normals known (`has_normal[i]` false: none), e.g. several scans'
  // targets moved into one frame: only the index is built. `oriented`: each normal faces the
  // sensor that saw its point.
  LineTarget(Points2 points, std::vector<Eigen::Vector2d> normals, std::vector<char> has_normal,
             double max_distance_m, bool oriented);
  ~LineTarget();
  LineTarget(const LineTarget&) = delete;
  LineTarget& operator=(const LineTarget&) = delete;

  const Points2& points() const { return points_; }
  const std::vector<Eigen::Vector2d>& normals() const { return normals_; }
  const std::vector<char>& has_normal() const { return has_normal_; }
  double max_distance_m() const { return max_distance_m_; }
  // The index of the target point nearest to `q` within max_distance_m, or -1; `d2` its
  // squared distance.
  int Nearest(const Eigen::Vector2d& q, double* d2 = nullptr) const;

 private:
  friend Pose2 RefinePointToLine(const LineTarget&, const Points2&, const Pose2&,
                                 const struct PointToLineOptions&, Eigen::Matrix3d*, int*);
  Points2 points_;
  double max_distance_m_;
  std::vector<Eigen::Vector2d> normals_;
  std::vector<char> has_normal_;
  bool oriented_ = false;
  std::unique_ptr<NearestPoints> nearest_;
};

// A 2D point-to-line ICP (Gauss-Newton on the distances of the current points to the lines
// through their nearest target point's neighbourhood): unlike point-to-point ICP it does
// not drag the samples along walls, which biases rotation. `start` is target_T_cur. `hessian`,
// when given, receives the weighted J^T J of the last iteration over (x, y, theta): its
// inverse times the range noise variance is the estimate's covariance, and a small
// eigenvalue a direction the scans do not fix (a corridor). `used` receives the number of
// points that took part.
// Correspondences are searched within the target's max_distance_m.
Pose2 RefinePointToLine(const LineTarget& target, const Points2& cur, const Pose2& start,
                        const PointToLineOptions& options = {}, Eigen::Matrix3d* hessian = nullptr,
                        int* used = nullptr);
// The same against a scan's points (`prev` in scan order), its target built for the call.
Pose2 RefinePointToLine(const Points2& prev, const Points2& cur, const Pose2& start,
                        const PointToLineOptions& options = {}, Eigen::Matrix3d* hessian = nullptr,
                        int* used = nullptr);

// How well a refinement's J^T J over (x, y, theta) fixes the translation: the eigenvalues
// of its translation block along its weakest direction (unit) and across it. Degenerate
// when the weak one is under `ratio` times the strong one: a corridor, along which a
// match slides.
struct TranslationFix {
  explicit TranslationFix(const Eigen::Matrix3d& hessian) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(hessian.topLeftCorner<2, 2>());
    weak = es.eigenvalues()(0);
    strong = es.eigenvalues()(1);
    weak_direction = es.eigenvectors().col(0);
  }
  bool Degenerate(double ratio) const { return weak < ratio * strong; }
  double Conditioning() const { return strong > 0.0 ? weak / strong : 0.0; }

  double weak = 0.0, strong = 0.0;
  Eigen::Vector2d weak_direction = Eigen::Vector2d::UnitX();
};

// `information` over (x, y, theta) with the translation direction `v` (unit) taken out: what a
// degenerate refinement does not fix says nothing.
inline Eigen::Matrix3d WithoutDirection(const Eigen::Matrix3d& information,
                                        const Eigen::Vector2d& v) {
  Eigen::Matrix3d keep = Eigen::Matrix3d::Identity();
  keep.topLeftCorner<2, 2>() -= v * v.transpose();
  return keep * information * keep;
}

}  // namespace omninav::egomotion
