#include "omninav/planning/two_arc_planner.h"

#include <algorithm>
#include <cmath>

namespace omninav::planning {
namespace {

// The pose after driving `s` metres along an arc of curvature k from `p`.
Pose2 Advance(const Pose2& p, double k, double s) {
  if (std::fabs(k) < 1e-9) {
    return Pose2(p.x + s * std::cos(p.theta), p.y + s * std::sin(p.theta), p.theta);
  }
  const double th = p.theta + k * s;
  return Pose2(p.x + (std::sin(th) - std::sin(p.theta)) / k,
               p.y - (std::cos(th) - std::cos(p.theta)) / k, NormalizeAngle(th));
}

constexpr double kNoRoutePenalty = 1e6;  // metres: after every arc with a route

}  // namespace

double FootprintAt(const RobotLimits& robot, const PoseSpread& spread, double sigma_k, double s_m) {
  return robot.radius_m + std::max(robot.margin_m, sigma_k * spread.LateralAt(s_m));
}

RouteCosts RouteCostsOf(const RobotLimits& robot, const PlannerOptions& options) {
  return {robot.radius_m + robot.margin_m, options.unknown_cost, options.undecided_cost,
          options.near_cost, options.clearance_cap_m};
}

std::vector<Pose2> SampleArcs(const Pose2& start, const Arc& first, const Arc& second,
                              double step_m) {
  std::vector<Pose2> out{start};
  for (const Arc* arc : {&first, &second}) {
    const Pose2 from = out.back();
    const int n = static_cast<int>(std::ceil(arc->length_m / step_m - 1e-9));
    for (int i = 1; i <= n; ++i) {
      out.push_back(Advance(from, arc->curvature_per_m, std::min(arc->length_m, i * step_m)));
    }
  }
  return out;
}

Eigen::Vector2d Subgoal(const ClearanceMap& map, const Pose2& world_T_robot,
                        const Eigen::Vector2d& goal, double margin_m) {
  if (map.Inside(goal)) return goal;
  const Eigen::Vector2d from = world_T_robot.translation();
  const Eigen::Vector2d dir = (goal - from).normalized();
  // Walk towards the goal until the map's edge (less the margin).
  double s = 0.0;
  const double step = map.map().resolution_m;
  while (map.Inside(from + (s + step + margin_m) * dir) && s < (goal - from).norm()) s += step;
  return from + s * dir;
}

std::optional<PlannedPath> PlanTwoArcs(const ClearanceMap& map, const RouteField* route,
                                       const Pose2& world_T_robot, const Eigen::Vector2d& goal,
                                       const RobotLimits& robot, const PlannerOptions& options,
                                       const PoseSpread& spread, double sigma_k) {
  const double need = robot.radius_m + robot.margin_m;
  const Eigen::Vector2d subgoal = Subgoal(map, world_T_robot, goal, need);
  std::vector<double> curvatures;
  const int n = std::max(1, options.curvature_samples);
  for (int i = 0; i < n; ++i) {
    curvatures.push_back(n == 1 ? 0.0 : robot.max_curvature_per_m * (2.0 * i / (n - 1) - 1.0));
  }
  // Near the goal, shorter paths too: else the robot circles round a goal closer than the
  // shortest candidate.
  std::vector<double> first_lengths = options.first_lengths;
  double min_length = options.min_length_m;
  const double to_goal = (subgoal - world_T_robot.translation()).norm();
  if (to_goal < 1.5 * options.min_length_m) {
    first_lengths.push_back(to_goal);
    min_length = std::min(min_length, to_goal);
  }
  if (route && !route->reaches()) route = nullptr;
  const auto distance_left = [&](const Eigen::Vector2d& end) {
    const double straight = (end - subgoal).norm();
    if (!route) return straight;
    const double known = route->Cost(end);
    return std::isfinite(known) ? known : kNoRoutePenalty + straight;
  };
  // The footprint per sample index, once per call (the samples of every candidate lie
  // i * sample_step_m along it).
  const auto longest_of = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  const double longest = longest_of(first_lengths) + longest_of(options.second_lengths);
  std::vector<double> footprint(static_cast<size_t>(std::ceil(longest / options.sample_step_m)) +
                                3);
  for (size_t i = 0; i < footprint.size(); ++i) {
    footprint[i] = FootprintAt(robot, spread, sigma_k, i * options.sample_step_m);
  }
  std::optional<PlannedPath> best;
  for (double k1 : curvatures) {
    for (double l1 : first_lengths) {
      for (double k2 : curvatures) {
        for (double l2 : options.second_lengths) {
          if (l2 == 0.0 && k2 != curvatures[n / 2]) continue;  // one straight-less first arc
          if (l1 + l2 < min_length - 1e-9) continue;
          const Arc a{k1, l1}, b{k2, l2};
          const std::vector<Pose2> samples = SampleArcs(world_T_robot, a, b, options.sample_step_m);
          double clearance = 1e9;
          bool admissible = true;
          for (size_t i = 0; i < samples.size(); ++i) {
            const double c = map.Clearance(samples[i].translation());
            clearance = std::min(clearance, c);
            if (c < footprint[i]) {
              admissible = false;
              break;
            }
          }
          if (!admissible) continue;
          const double left = distance_left(samples.back().translation());
          const double cost =
              options.w_goal * left + options.w_length * (l1 + l2) -
              options.w_clearance * std::min(clearance - need, options.clearance_cap_m);
          if (!best || cost < best->cost) {
            best = PlannedPath{a, b, samples, l1 + l2, clearance, cost, subgoal};
          }
        }
      }
    }
  }
  return best;
}

double FreeDistance(const ClearanceMap& map, const PlannedPath& path, const RobotLimits& robot,
                    const PoseSpread& spread, double sigma_k, double max_m, double step_m) {
  const auto blocked = [&](const Pose2& p, double s) {
    return map.Clearance(p.translation()) < FootprintAt(robot, spread, sigma_k, s);
  };
  double s = 0.0;
  for (size_t i = 1; i < path.samples.size(); ++i) {
    const double step = (path.samples[i].translation() - path.samples[i - 1].translation()).norm();
    if (blocked(path.samples[i], s + step)) return s;
    s += step;
    if (s >= max_m) return max_m;
  }
  const double k =
      path.second.length_m > 0 ? path.second.curvature_per_m : path.first.curvature_per_m;
  Pose2 p = path.samples.back();
  while (s < max_m) {
    p = Advance(p, k, step_m);
    if (blocked(p, s + step_m)) break;
    s += step_m;
  }
  return std::min(s, max_m);
}

Command SpeedCommand(const SpeedInputs& in, const RobotLimits& robot, const SpeedOptions& options) {
  // v L + v^2 / (2 a) = d  =>  v = a (sqrt(L^2 + 2 d / a) - L).
  const double a = robot.max_decel_mps2;
  const double L = options.latency_s;
  const double d = std::max(0.0, in.free_distance_m - options.sigma_k * in.spread.along_sigma_m);
  double v = std::min(robot.max_speed_mps, a * (std::sqrt(L * L + 2.0 * d / a) - L));
  if (in.unknown_distance_m < options.slow_near_unknown_m) v *= options.unknown_factor;
  v = std::min(v, in.current_speed_mps + robot.max_accel_mps2 * in.dt_s);
  // Braking harder than the limit would be needed only if the law above was violated before;
  // stopping within the free distance takes precedence.
  v = std::max(0.0, v);
  double omega = v * in.curvature_per_m;
  if (std::fabs(omega) > robot.max_omega_radps) {
    const double scale = robot.max_omega_radps / std::fabs(omega);
    v *= scale;
    omega *= scale;
  }
  return {v, omega};
}

}  // namespace omninav::planning
