// Point-feature ego-motion alone (Sec. IV-A) on a log with reference poses: for each pair of
// consecutive scans, the motion of the two-pair search against the reference. A first
// baseline for the ego-motion issue; the full estimator (lines, ICP cross-check) is to come.
//
//   build/bench/egomotion_points LOG    (Carmen log or log v1)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "omninav/core/errors.h"
#include "omninav/egomotion/scan_features.h"
#include "omninav/io/record_source.h"

int main(int argc, char** argv) {
  using namespace omninav;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s LOG\n", argv[0]);
    return 64;
  }
  try {
    auto source = io::OpenLog(argv[1]);
    const LrfConfig& lrf = source->sensors().lrf;
    const Pose2 robot_T_lrf = lrf.mount.planar();
    egomotion::Points2 prev_features;
    Pose2 prev_ref;
    bool have_prev = false, have_ref = false;
    Pose2 ref;
    std::vector<double> trans_err, rot_err, ms, counts;
    int pairs = 0, matched = 0, success = 0;
    while (auto r = source->Next()) {
      if (const auto* t = std::get_if<TruthRecord>(&*r)) {
        ref = t->world_T_robot;
        have_ref = true;
        continue;
      }
      const auto* scan = std::get_if<LaserRecord>(&*r);
      if (scan == nullptr || !have_ref) continue;
      const auto t0 = std::chrono::steady_clock::now();
      egomotion::Points2 features = egomotion::ExtractPointFeatures(*scan, lrf);
      counts.push_back(static_cast<double>(features.size()));
      if (have_prev) {
        ++pairs;
        const auto m = egomotion::MatchPoints(prev_features, features);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                         .count());
        if (m) {
          ++matched;
          // The reference motion of the LRF frame between the two scans.
          const Pose2 truth = robot_T_lrf.inverse() * Between(prev_ref, ref) * robot_T_lrf;
          const Pose2 err = Between(truth, m->prev_T_cur);
          const double et = err.translation().norm();
          const double er = std::fabs(err.theta);
          trans_err.push_back(et);
          rot_err.push_back(er);
          success += et <= 0.10 && er <= 2.0 * M_PI / 180.0;
        }
      }
      prev_features = std::move(features);
      prev_ref = ref;
      have_prev = true;
    }
    auto median = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("%s: %d scan pairs, median %.0f point features per scan\n", argv[1], pairs,
                median(counts));
    std::printf("point matching found a motion for %d (%.1f%%); within 10 cm and 2 deg: %.1f%% of "
                "all pairs\n",
                matched, 100.0 * matched / std::max(1, pairs), 100.0 * success / std::max(1, pairs));
    std::printf("median error of the matched: %.3f m, %.2f deg; median time per pair %.3f ms\n",
                median(trans_err), median(rot_err) * 180.0 / M_PI, median(ms));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "egomotion_points: %s\n", e.what());
    return 2;
  }
  return 0;
}
