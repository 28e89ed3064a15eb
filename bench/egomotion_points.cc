// Baselines for the ego-motion issue on a log with reference poses: for each pair of
// consecutive scans, the motion from the point features alone (Sec. IV-A, two-pair search),
// and from PCL ICP on the raw points started from identity and from odometry, against the
// reference. Success = within 10 cm and 2 degrees.
//
//   build/bench/egomotion_points LOG    (Carmen log or log v1)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omninav/core/errors.h"
#include "omninav/core/trajectory.h"
#include "omninav/egomotion/estimator.h"
#include "omninav/egomotion/evaluation.h"
#include "omninav/egomotion/icp.h"
#include "omninav/egomotion/line_features.h"
#include "omninav/egomotion/scan_features.h"
#include "omninav/io/record_source.h"

namespace {

using namespace omninav;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Scan {
  LaserRecord record;
  Pose2 reference;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s LOG\n", argv[0]);
    return 64;
  }
  try {
    auto source = io::OpenLog(argv[1]);
    const LrfConfig lrf = source->sensors().lrf;
    const Pose2 robot_T_lrf = lrf.mount.planar();
    std::vector<Scan> scans;
    Trajectory odometry;
    std::optional<Pose2> ref;
    while (auto r = source->Next()) {
      if (const auto* t = std::get_if<TruthRecord>(&*r)) ref = t->world_T_robot;
      if (const auto* o = std::get_if<OdomRecord>(&*r)) odometry.Add(o->time_s, o->odom_T_robot);
      if (const auto* s = std::get_if<LaserRecord>(&*r); s != nullptr && ref) {
        scans.push_back({*s, *ref});
      }
    }
    auto in_lrf = [&](const Pose2& robot_motion) {
      return robot_T_lrf.inverse() * robot_motion * robot_T_lrf;
    };
    struct Method {
      Method(std::string n, std::function<std::optional<Pose2>(size_t)> e)
          : name(std::move(n)), estimate(std::move(e)) {}
      std::string name;
      std::function<std::optional<Pose2>(size_t)> estimate;
      int success = 0;
      int answered = 0;
      std::vector<double> trans, rot, ms;
    };
    std::vector<egomotion::Points2> points(scans.size()), features(scans.size());
    std::vector<std::vector<egomotion::LineFeature>> lines(scans.size());
    for (size_t i = 0; i < scans.size(); ++i) {
      points[i] = egomotion::ScanToPoints(scans[i].record, lrf);
      features[i] = egomotion::ExtractPointFeatures(scans[i].record, lrf);
      lines[i] = egomotion::ExtractLines(scans[i].record, lrf);
    }
    auto odom_motion = [&](size_t i) -> std::optional<Pose2> {
      const auto a = odometry.At(scans[i - 1].record.time_s);
      const auto b = odometry.At(scans[i].record.time_s);
      if (!a || !b) return std::nullopt;
      return in_lrf(Between(*a, *b));
    };
    std::vector<Method> methods;
    methods.emplace_back("point features (two-pair search)", [&](size_t i) -> std::optional<Pose2> {
      const auto m = egomotion::MatchPoints(features[i - 1], features[i]);
      if (!m) return std::nullopt;
      return m->prev_T_cur;
    });
    methods.emplace_back(
        "points + lines (eq. 11, no odometry)", [&](size_t i) -> std::optional<Pose2> {
          const auto m = egomotion::MatchPoints(features[i - 1], features[i]);
          egomotion::Points2 p, c;
          std::optional<double> rotation;
          Pose2 guess;
          if (m) {
            for (const auto& [a, b] : m->pairs) {
              p.push_back(features[i - 1][a]);
              c.push_back(features[i][b]);
            }
            rotation = m->prev_T_cur.theta;
            guess = m->prev_T_cur;
          }
          const auto pairs = egomotion::MatchLines(lines[i - 1], lines[i], guess);
          const auto est =
              egomotion::EstimateCombined(p, c, rotation, lines[i - 1], lines[i], pairs);
          if (!est) return std::nullopt;
          return est->prev_T_cur;
        });
    std::vector<egomotion::ScanFeatures> sf(scans.size());
    for (size_t i = 0; i < scans.size(); ++i) {
      sf[i] = egomotion::ComputeFeatures(scans[i].record, lrf, {});
    }
    methods.emplace_back("hybrid (features, then ICP, cross-checked)",
                         [&](size_t i) -> std::optional<Pose2> {
                           const auto e = egomotion::EstimateMotion(sf[i - 1], sf[i]);
                           if (!e) return std::nullopt;
                           return e->prev_T_cur;
                         });
    methods.emplace_back("PCL ICP from identity (0.5 m)", [&](size_t i) -> std::optional<Pose2> {
      egomotion::IcpOptions o;
      o.max_correspondence_m = 0.5;
      return egomotion::IcpAlign(points[i - 1], points[i], Pose2(), o).prev_T_cur;
    });
    methods.emplace_back("PCL ICP from odometry (0.2 m)", [&](size_t i) -> std::optional<Pose2> {
      const auto guess = odom_motion(i);
      if (!guess) return std::nullopt;
      egomotion::IcpOptions o;
      o.max_correspondence_m = 0.2;
      return egomotion::IcpAlign(points[i - 1], points[i], *guess, o).prev_T_cur;
    });
    methods.emplace_back("odometry alone", odom_motion);
    const size_t pairs = scans.size() > 0 ? scans.size() - 1 : 0;
    for (Method& m : methods) {
      for (size_t i = 1; i < scans.size(); ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto est = m.estimate(i);
        m.ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        if (!est) continue;
        ++m.answered;
        const Pose2 truth = in_lrf(Between(scans[i - 1].reference, scans[i].reference));
        const Pose2 err = Between(truth, *est);
        const double et = err.translation().norm();
        const double er = std::fabs(err.theta);
        m.trans.push_back(et);
        m.rot.push_back(er);
        m.success += egomotion::WithinSuccess(err);
      }
    }
    std::vector<double> counts, line_counts;
    for (const auto& f : features) counts.push_back(static_cast<double>(f.size()));
    for (const auto& l : lines) line_counts.push_back(static_cast<double>(l.size()));
    std::printf("%s: %zu scan pairs, median %.0f point features and %.0f lines per scan\n", argv[1],
                pairs, Median(counts), Median(line_counts));
    std::printf("%-44s %9s %9s %10s %10s %9s\n", "method", "answered", "success", "med err m",
                "med err deg", "med ms");
    for (const Method& m : methods) {
      std::printf("%-44s %8.1f%% %8.1f%% %10.3f %10.2f %9.3f\n", m.name.c_str(),
                  100.0 * m.answered / std::max<size_t>(1, pairs),
                  100.0 * m.success / std::max<size_t>(1, pairs), Median(m.trans),
                  Median(m.rot) * 180.0 / M_PI, Median(m.ms));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "egomotion_points: %s\n", e.what());
    return 2;
  }
  return 0;
}
