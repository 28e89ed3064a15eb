#include "omninav/sim/panorama_renderer.h"

#include <algorithm>
#include <cmath>

namespace omninav::sim {
namespace {

// A lattice value in [0, 1) for integer point (x, y, z) of pattern `salt` (SplitMix64).
double LatticeValue(int64_t x, int64_t y, int64_t z, uint64_t salt) {
  uint64_t h = salt ^ (static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ull) ^
               (static_cast<uint64_t>(y) * 0xC2B2AE3D27D4EB4Full) ^
               (static_cast<uint64_t>(z) * 0x165667B19E3779F9ull);
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Value noise: the lattice values at spacing `cell` interpolated trilinearly (smoothstep),
// in [0, 1).
double ValueNoise(double x, double y, double z, double cell, uint64_t salt) {
  const double fx = x / cell, fy = y / cell, fz = z / cell;
  const double ix = std::floor(fx), iy = std::floor(fy), iz = std::floor(fz);
  auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double u = smooth(fx - ix), v = smooth(fy - iy), w = smooth(fz - iz);
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = c >> 1 & 1, dz = c >> 2 & 1;
    const double weight = (dx ? u : 1.0 - u) * (dy ? v : 1.0 - v) * (dz ? w : 1.0 - w);
    sum += weight * LatticeValue(static_cast<int64_t>(ix) + dx, static_cast<int64_t>(iy) + dy,
                                 static_cast<int64_t>(iz) + dz, salt);
  }
  return sum;
}

}  // namespace

const char* SurfaceKindName(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::kNone:
      return "none";
    case SurfaceKind::kTextured:
      return "textured";
    case SurfaceKind::kRepetitive:
      return "repetitive";
    case SurfaceKind::kUntextured:
      return "untextured";
    case SurfaceKind::kFloor:
      return "floor";
    case SurfaceKind::kEdge:
      return "edges";
    case SurfaceKind::kTop:
      return "tops";
  }
  return "?";
}

StereoConfig PanoramaRenderer::Scaled(const StereoConfig& config, int scale) {
  StereoConfig fine = config;
  fine.width = config.width * scale;
  fine.height = config.height * scale;
  fine.focal_px = config.focal_px * scale;
  fine.v0_px = (config.v0_px + 0.5) * scale - 0.5;
  // Fine column c' looks where panorama column (c' + 0.5) / scale - 0.5 does.
  fine.mount.yaw = config.mount.yaw + 2.0 * M_PI * (0.5 / scale - 0.5) / config.width;
  fine.min_disparity_px = config.min_disparity_px * scale;
  fine.max_disparity_px = config.max_disparity_px * scale;
  return fine;
}

PanoramaRenderer::PanoramaRenderer(const RayCaster& caster, const StereoConfig& config,
                                   const ImageOptions& options, uint64_t seed)
    : caster_(caster),
      config_(config),
      model_(config),
      fine_(Scaled(config, options.scale)),
      options_(options),
      rng_(seed) {}

double PanoramaRenderer::Texture(int object, double x, double y, double z) const {
  const bool floor = object < 0;
  if (floor && !caster_.FloorTextured({x, y})) return 110.0;
  if (!floor && !caster_.world().objects[object].textured) return 128.0;
  const uint64_t salt = 0x5DEECE66Dull * static_cast<uint64_t>(object + 2);
  const double c = options_.texture_cell_m;
  if (!floor && caster_.world().objects[object].repetitive) {
    // Stripes 8 cm apart in height, the same all along the surface, a faint noise on them.
    const double stripe = std::sin(2.0 * M_PI * z / 0.08) > 0.0 ? 1.0 : -1.0;
    const double faint = 2.0 * ValueNoise(x, y, z, c, salt) - 1.0;
    return 128.0 * (1.0 + options_.texture_contrast * (0.8 * stripe + 0.2 * faint));
  }
  const double n = 0.6 * ValueNoise(x, y, z, c, salt) + 0.4 * ValueNoise(x, y, z, 3.0 * c, ~salt);
  const double mean = floor ? 110.0 : 128.0;
  return mean * (1.0 + options_.texture_contrast * (2.0 * n - 1.0));
}

void PanoramaRenderer::RenderView(const Pose2& world_T_robot, double z_camera, double gain,
                                  cv::Mat* image) {
  const StereoConfig& fine = fine_.config();
  *image = cv::Mat(fine.height, fine.width, CV_8UC1);
  const Eigen::Vector2d origin = world_T_robot * Eigen::Vector2d(fine.mount.x, fine.mount.y);
  const double max_rho = fine_.RhoFromDisparity(fine.min_disparity_px) * 1.5;
  std::normal_distribution<double> noise(0.0, options_.noise_sigma);
  const double c = std::cos(world_T_robot.theta), s = std::sin(world_T_robot.theta);
  const int n = std::max(1, options_.samples);
  std::vector<double> sum(fine.height);
  for (int col = 0; col < fine.width; ++col) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int j = 0; j < n; ++j) {
      const double a = fine_.ColumnBearing(col) + 2.0 * M_PI * ((j + 0.5) / n - 0.5) / fine.width;
      const double ca = n == 1 ? fine_.ColumnCos(col) : std::cos(a);
      const double sa = n == 1 ? fine_.ColumnSin(col) : std::sin(a);
      const Eigen::Vector2d dir(c * ca - s * sa, s * ca + c * sa);
      caster_.ColumnCrossings(origin, dir, &crossings_);
      for (int row = 0; row < fine.height; ++row) {
        for (int i = 0; i < n; ++i) {
          const double slope = (fine.v0_px - (row + (i + 0.5) / n - 0.5)) / fine.focal_px;
          const auto hit = caster_.FirstHit(crossings_, z_camera, slope, max_rho, true);
          double v = 90.0;  // beyond the range: a distant, featureless background
          if (hit) {
            const Eigen::Vector2d p = origin + hit->rho_m * dir;
            v = Texture(hit->object, p.x(), p.y(), hit->z_m);
          }
          sum[row] += v;
        }
      }
    }
    for (int row = 0; row < fine.height; ++row) {
      double value = sum[row] / (n * n);
      const double edge = 2.0 * row / (fine.height - 1) - 1.0;  // -1 top .. 1 bottom
      value *= gain * (1.0 - options_.vignetting * edge * edge);
      value += noise(rng_);
      image->at<uint8_t>(row, col) = static_cast<uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    }
  }
}

void PanoramaRenderer::RenderTruth(const Pose2& world_T_robot, PanoramaPair* pair) {
  pair->truth_disparity = cv::Mat::zeros(config_.height, config_.width, CV_32FC1);
  pair->kind = cv::Mat::zeros(config_.height, config_.width, CV_8UC1);
  const Eigen::Vector2d origin = world_T_robot * Eigen::Vector2d(config_.mount.x, config_.mount.y);
  const double max_rho = model_.RhoFromDisparity(config_.min_disparity_px);
  const double c = std::cos(world_T_robot.theta), s = std::sin(world_T_robot.theta);
  for (int col = 0; col < config_.width; ++col) {
    const Eigen::Vector2d dir(c * model_.ColumnCos(col) - s * model_.ColumnSin(col),
                              s * model_.ColumnCos(col) + c * model_.ColumnSin(col));
    caster_.ColumnCrossings(origin, dir, &crossings_);
    for (int row = 0; row < config_.height; ++row) {
      const auto hit =
          caster_.FirstHit(crossings_, config_.mount.z, model_.RowSlope(row), max_rho, true);
      if (!hit) continue;
      pair->truth_disparity.at<float>(row, col) =
          static_cast<float>(model_.DisparityFromRho(hit->rho_m));
      pair->kind.at<uint8_t>(row, col) =
          static_cast<uint8_t>(Kind(*hit, origin + hit->rho_m * dir));
    }
  }
  // Depth edges: a 4-neighbour sees a surface (or nothing) at least 1 px of disparity off.
  const cv::Mat d = pair->truth_disparity.clone();
  for (int row = 0; row < config_.height; ++row) {
    for (int col = 0; col < config_.width; ++col) {
      if (d.at<float>(row, col) <= 0.0f) continue;
      if (pair->kind.at<uint8_t>(row, col) == static_cast<uint8_t>(SurfaceKind::kTop)) continue;
      const int neighbours[4][2] = {{row - 1, col}, {row + 1, col}, {row, col - 1}, {row, col + 1}};
      for (const auto& n : neighbours) {
        const int r = n[0], k = (n[1] + config_.width) % config_.width;
        if (r < 0 || r >= config_.height) continue;
        if (std::fabs(d.at<float>(r, k) - d.at<float>(row, col)) >= 1.0f) {
          pair->kind.at<uint8_t>(row, col) = static_cast<uint8_t>(SurfaceKind::kEdge);
          break;
        }
      }
    }
  }
}

SurfaceKind PanoramaRenderer::Kind(const RayCaster::Hit& hit, const Eigen::Vector2d& p) const {
  if (hit.object < 0) {
    return caster_.FloorTextured(p) ? SurfaceKind::kFloor : SurfaceKind::kUntextured;
  }
  if (!hit.textured) return SurfaceKind::kUntextured;
  if (hit.z_m >= caster_.world().objects[hit.object].z_max_m - 1e-6) return SurfaceKind::kTop;
  return caster_.world().objects[hit.object].repetitive ? SurfaceKind::kRepetitive
                                                        : SurfaceKind::kTextured;
}

PanoramaPair PanoramaRenderer::Render(const Pose2& world_T_robot, bool with_truth) {
  PanoramaPair pair;
  RenderView(world_T_robot, config_.mount.z, 1.0, &pair.lower);
  RenderView(world_T_robot, config_.mount.z + config_.baseline_m, options_.upper_gain, &pair.upper);
  if (with_truth) RenderTruth(world_T_robot, &pair);
  return pair;
}

}  // namespace omninav::sim
