#include <cmath>

#include "omninav/sim/sensor_simulators.h"

namespace omninav::sim {

StereoSimulator::StereoSimulator(const RayCaster& caster, const StereoConfig& config,
                                 const SimulatorOptions& options, uint64_t seed)
    : caster_(caster), model_(config), options_(options), rng_(seed) {}

StereoRecord StereoSimulator::Frame(double time_s, const Pose2& world_T_robot) {
  const StereoConfig& cfg = model_.config();
  StereoRecord rec{time_s, "", DisparityImage(cfg.width, cfg.height)};
  const Eigen::Vector2d origin = world_T_robot * Eigen::Vector2d(cfg.mount.x, cfg.mount.y);
  const double z_ref = cfg.mount.z;
  const double z_up = cfg.mount.z + cfg.baseline_m;
  // Beyond this the disparity is below the matcher's range anyway.
  const double max_rho = model_.RhoFromDisparity(cfg.min_disparity_px) * 1.5;
  std::normal_distribution<double> noise(0.0, cfg.disparity_sigma_px);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_real_distribution<double> outlier(cfg.min_disparity_px, cfg.max_disparity_px);
  const double c = std::cos(world_T_robot.theta);
  const double s = std::sin(world_T_robot.theta);
  for (int col = 0; col < cfg.width; ++col) {
    // The column's bearing in the world frame.
    const Eigen::Vector2d dir(c * model_.ColumnCos(col) - s * model_.ColumnSin(col),
                              s * model_.ColumnCos(col) + c * model_.ColumnSin(col));
    caster_.ColumnCrossings(origin, dir, &crossings_);
    for (int row = 0; row < cfg.height; ++row) {
      if (options_.noise && uniform(rng_) < options_.stereo_outlier) {
        rec.disparity.at(row, col) =
            static_cast<uint16_t>(std::lround(outlier(rng_) * cfg.disparity_scale));
        continue;
      }
      const auto hit = caster_.FirstHit(crossings_, z_ref, model_.RowSlope(row), max_rho, true);
      if (!hit || !hit->textured) continue;
      if (hit->object < 0 && !caster_.FloorTextured(origin + hit->rho_m * dir)) continue;
      if (caster_.Occluded(crossings_, z_up, hit->rho_m, hit->z_m)) continue;
      if (options_.noise && uniform(rng_) < options_.stereo_dropout) continue;
      double d = model_.DisparityFromRho(hit->rho_m);
      if (options_.noise) d += noise(rng_);
      if (d < cfg.min_disparity_px || d > cfg.max_disparity_px) continue;
      rec.disparity.at(row, col) = static_cast<uint16_t>(std::lround(d * cfg.disparity_scale));
    }
  }
  return rec;
}

}  // namespace omninav::sim
