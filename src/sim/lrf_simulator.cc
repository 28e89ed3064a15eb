#include <algorithm>
#include <cmath>

#include "omninav/sim/sensor_simulators.h"

namespace omninav::sim {

LrfSimulator::LrfSimulator(const RayCaster& caster, const LrfConfig& config,
                           const SimulatorOptions& options, uint64_t seed)
    : caster_(caster), config_(config), options_(options), rng_(seed) {}

LaserRecord LrfSimulator::Scan(double time_s, const Pose2& world_T_robot) {
  const Pose2 world_T_lrf = world_T_robot * config_.mount.planar();
  const Eigen::Vector2d origin = world_T_lrf.translation();
  std::normal_distribution<double> noise(0.0, config_.range_sigma_m);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  LaserRecord scan{time_s, std::vector<double>(config_.beams, config_.range_max_m)};
  for (int i = 0; i < config_.beams; ++i) {
    const double bearing = world_T_lrf.theta + config_.BeamBearing(i);
    caster_.ColumnCrossings(origin, {std::cos(bearing), std::sin(bearing)}, &crossings_);
    // Glass (`lrf: false`) is not there for the LRF.
    crossings_.erase(std::remove_if(crossings_.begin(), crossings_.end(),
                                    [&](const RayCaster::Crossing& c) {
                                      return !caster_.world().objects[c.object].lrf_visible;
                                    }),
                     crossings_.end());
    const auto hit = caster_.FirstHit(crossings_, config_.mount.z, 0.0, config_.range_max_m, false);
    if (!hit) continue;
    // A dark surface returns only a share of the beams (drawn only for such surfaces, so
    // that other worlds keep their random streams).
    const double returns = caster_.world().objects[hit->object].lrf_return;
    if (returns < 1.0 && uniform(rng_) >= returns) continue;
    double range = hit->rho_m;
    if (options_.noise) {
      if (uniform(rng_) < options_.lrf_dropout) continue;
      range += noise(rng_);
    }
    if (range > 0.0 && range < config_.range_max_m) scan.ranges_m[i] = range;
  }
  return scan;
}

}  // namespace omninav::sim
