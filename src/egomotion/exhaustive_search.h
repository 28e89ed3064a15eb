#pragma once

// Internal to the ego-motion module (egomotion/icp.cc and its test): the correspondence
// search omninav gives PCL's ICP.

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace omninav::egomotion {

// The correspondence search given to PCL's ICP: exhaustive, exact. PCL's default, KdTreeFLANN,
// enters an OpenMP parallel region for every query (FLANN's knnSearch), which costs 2.6 us a
// query on one core here where a scan's few hundred points are searched whole in 0.2-0.4 us.
// The same answers: the nearest points by the same single-precision squared distance (x, y
// and z summed in that order, as FLANN's L2_Simple), the lower index first on a tie.
class ExhaustiveSearch : public pcl::search::KdTree<pcl::PointXYZ> {
 public:
  ExhaustiveSearch() : pcl::search::KdTree<pcl::PointXYZ>(/*sorted=*/true) {}
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override {
    input_ = cloud;
    indices_ = indices;
  }
  int nearestKSearch(const pcl::PointXYZ& q, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    k_indices.clear();
    k_sqr_distances.clear();
    if (!input_ || k <= 0) return 0;
    if (k == 1 && !indices_) return Nearest(q, &k_indices, &k_sqr_distances);  // what ICP asks
    candidates_.clear();
    auto consider = [&](pcl::index_t i) {
      candidates_.emplace_back(SquaredDistance(q, (*input_)[i]), i);
    };
    if (indices_) {
      for (const pcl::index_t i : *indices_) consider(i);
    } else {
      for (size_t i = 0; i < input_->size(); ++i) consider(static_cast<pcl::index_t>(i));
    }
    const size_t n = std::min(candidates_.size(), static_cast<size_t>(k));
    std::partial_sort(candidates_.begin(), candidates_.begin() + n, candidates_.end());
    for (size_t j = 0; j < n; ++j) {
      k_sqr_distances.push_back(candidates_[j].first);
      k_indices.push_back(candidates_[j].second);
    }
    return static_cast<int>(n);
  }

 private:
  static float SquaredDistance(const pcl::PointXYZ& q, const pcl::PointXYZ& p) {
    float d = 0.0f;
    for (const float diff : {q.x - p.x, q.y - p.y, q.z - p.z}) d += diff * diff;
    return d;
  }
  int Nearest(const pcl::PointXYZ& q, pcl::Indices* k_indices,
              std::vector<float>* k_sqr_distances) const {
    if (input_->empty()) return 0;
    float best = SquaredDistance(q, (*input_)[0]);
    pcl::index_t best_i = 0;
    for (size_t i = 1; i < input_->size(); ++i) {
      const float d = SquaredDistance(q, (*input_)[i]);
      if (d < best) {
        best = d;
        best_i = static_cast<pcl::index_t>(i);
      }
    }
    k_indices->push_back(best_i);
    k_sqr_distances->push_back(best);
    return 1;
  }
  mutable std::vector<std::pair<float, pcl::index_t>> candidates_;
};

}  // namespace omninav::egomotion
