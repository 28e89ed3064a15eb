#include "omninav/egomotion/scan_features.h"

#include <cmath>

namespace omninav::egomotion {

Points2 ScanToPoints(const LaserRecord& scan, const LrfConfig& lrf, std::vector<int>* beams) {
  Points2 points;
  if (beams) beams->clear();
  const int n = std::min(static_cast<int>(scan.ranges_m.size()), lrf.beams);
  for (int i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i];
    if (!lrf.IsReturn(r)) continue;
    const double a = lrf.BeamBearing(i);
    points.emplace_back(r * std::cos(a), r * std::sin(a));
    if (beams) beams->push_back(i);
  }
  return points;
}

Points2 ExtractPointFeatures(const LaserRecord& scan, const LrfConfig& lrf,
                             const PointFeatureOptions& options) {
  std::vector<int> beams;
  const Points2 pts = ScanToPoints(scan, lrf, &beams);
  // Segments of consecutive returns without a range jump (a missing return also splits).
  struct Segment {
    int first, last;
    double mean_range;
  };
  std::vector<Segment> segments;
  for (size_t k = 0; k < pts.size(); ++k) {
    const double r = scan.ranges_m[beams[k]];
    const bool split =
        k == 0 || beams[k] != beams[k - 1] + 1 ||
        std::fabs(r - scan.ranges_m[beams[k - 1]]) > options.jump_m + options.jump_per_m * r;
    if (split) segments.push_back({static_cast<int>(k), static_cast<int>(k), 0.0});
    segments.back().last = static_cast<int>(k);
  }
  for (Segment& s : segments) {
    double sum = 0.0;
    for (int k = s.first; k <= s.last; ++k) sum += scan.ranges_m[beams[k]];
    s.mean_range = sum / (s.last - s.first + 1);
  }
  Points2 features;
  for (size_t i = 1; i + 1 < segments.size(); ++i) {
    const Segment& s = segments[i];
    if ((pts[s.last] - pts[s.first]).norm() > options.max_extent_m) continue;
    // Both neighbours must be adjacent beams (not a gap of missing returns) and farther.
    const Segment& before = segments[i - 1];
    const Segment& after = segments[i + 1];
    if (beams[before.last] + 1 != beams[s.first] || beams[s.last] + 1 != beams[after.first]) {
      continue;
    }
    const double near_before = scan.ranges_m[beams[before.last]];
    const double near_after = scan.ranges_m[beams[after.first]];
    if (near_before - s.mean_range < options.min_clearance_m ||
        near_after - s.mean_range < options.min_clearance_m) {
      continue;
    }
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int k = s.first; k <= s.last; ++k) c += pts[k];
    features.push_back(c / (s.last - s.first + 1));
  }
  return features;
}

}  // namespace omninav::egomotion
