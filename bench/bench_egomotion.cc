// Time per scan pair of the ego-motion methods on the same pairs, side by side with PCL ICP
// alone (the baseline the ego-motion issue names): each method's time for a pair includes
// its per-scan work on the new scan (points, features, likelihood grid) and the estimate.
// "scan to map" is the tracker: the hybrid scan-to-scan estimate, then its refinement
// against the local map of key scans and the map's update (the default pose source online).
// Medians and 95th percentiles over all pairs and rounds, on one core. Every ICP here (the
// baseline and the hybrid's cross-check) is PCL's IterativeClosestPoint with omninav's
// exhaustive correspondence search (egomotion/icp.cc: KdTreeFLANN's per-query OpenMP region
// cost more than the search).
//
//   build/bench/bench_egomotion [LOG] [--rounds N] [--pairs N]
//   (LOG: a Carmen log or a log v1; default: the bundled sample, data/sample)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omninav/core/errors.h"
#include "omninav/core/statistics.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/egomotion/icp.h"
#include "omninav/egomotion/scan_features.h"
#include "omninav/egomotion/tracker.h"
#include "omninav/io/record_source.h"

namespace {

using namespace omninav;
using Clock = std::chrono::steady_clock;

}  // namespace

int main(int argc, char** argv) {
  std::string log = std::string(OMNINAV_SOURCE_DIR) + "/data/sample";
  int rounds = 3;
  size_t max_pairs = 1000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc) {
      rounds = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--pairs") && i + 1 < argc) {
      max_pairs = static_cast<size_t>(std::atol(argv[++i]));
    } else if (argv[i][0] != '-') {
      log = argv[i];
    } else {
      std::fprintf(stderr, "usage: %s [LOG] [--rounds N] [--pairs N]\n", argv[0]);
      return 64;
    }
  }
  try {
    io::ReadOptions read;
    read.load_images = false;  // the LRF alone
    auto source = io::OpenLog(log, read);
    const LrfConfig lrf = source->sensors().lrf;
    std::vector<LaserRecord> scans;
    while (auto r = source->Next()) {
      if (const auto* s = std::get_if<LaserRecord>(&*r)) scans.push_back(*s);
      if (scans.size() > max_pairs) break;
    }
    if (scans.size() < 2) {
      std::fprintf(stderr, "%s: fewer than two LRF scans\n", log.c_str());
      return 2;
    }
    struct Method {
      std::string name;
      std::function<void(size_t)> run;  // the pair (i - 1, i)
      std::vector<double> ms;
    };
    egomotion::EstimatorOptions features_options;
    features_options.method = egomotion::Method::kFeatures;
    const egomotion::EstimatorOptions hybrid_options;  // the default: hybrid, no odometry
    egomotion::ScanFeatures prev_f, prev_h;
    egomotion::Points2 prev_points;
    egomotion::IcpOptions icp_options;
    icp_options.max_correspondence_m = 0.5;  // the identity-started baseline of the issue
    std::vector<Method> methods;
    methods.push_back({"features (Sec. IV)",
                       [&](size_t i) {
                         auto cur = egomotion::ComputeFeatures(scans[i], lrf, features_options);
                         if (i > 0) egomotion::EstimateMotion(prev_f, cur, features_options);
                         prev_f = std::move(cur);
                       },
                       {}});
    methods.push_back({"hybrid (default)",
                       [&](size_t i) {
                         auto cur = egomotion::ComputeFeatures(scans[i], lrf, hybrid_options);
                         if (i > 0) egomotion::EstimateMotion(prev_h, cur, hybrid_options);
                         prev_h = std::move(cur);
                       },
                       {}});
    std::optional<egomotion::EgoMotionTracker> tracker;
    size_t map_bytes_max = 0, keys_max = 0;
    methods.push_back({"scan to map (tracker, default)",
                       [&](size_t i) {
                         if (i == 0) tracker.emplace(lrf, hybrid_options);
                         tracker->AddScan(scans[i]);
                         map_bytes_max =
                             std::max(map_bytes_max, tracker->local_map().memory_bytes());
                         keys_max = std::max(keys_max, tracker->local_map().key_scans());
                       },
                       {}});
    methods.push_back({"PCL ICP alone, from identity",
                       [&](size_t i) {
                         auto cur = egomotion::ScanToPoints(scans[i], lrf);
                         if (i > 0) egomotion::IcpAlign(prev_points, cur, Pose2(), icp_options);
                         prev_points = std::move(cur);
                       },
                       {}});
    for (int round = 0; round < rounds; ++round) {
      for (Method& m : methods) {
        for (size_t i = 0; i < scans.size(); ++i) {
          const auto t0 = Clock::now();
          m.run(i);
          const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
          if (i > 0) m.ms.push_back(ms);
        }
      }
    }
    const double icp_median = Percentile(methods.back().ms, 0.5);
    std::printf("%s: %zu scan pairs x %d rounds\n", log.c_str(), scans.size() - 1, rounds);
    std::printf("%-32s %12s %12s %14s\n", "method", "median ms", "p95 ms", "vs PCL ICP");
    for (const Method& m : methods) {
      const double median = Percentile(m.ms, 0.5);
      std::printf("%-32s %12.3f %12.3f %13.2fx\n", m.name.c_str(), median, Percentile(m.ms, 0.95),
                  icp_median > 0 ? median / icp_median : 0.0);
    }
    std::printf("local map: at most %zu key scans, %.2f MB\n", keys_max, map_bytes_max / 1e6);
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
