#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/core/sensor_config.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/stereo/omni_stereo_model.h"

namespace omninav::sim {

// What a panorama pixel's line of sight meets, for judging a matcher by surface.
enum class SurfaceKind : uint8_t {
  kNone = 0,    // nothing within the matcher's range
  kTextured,    // an object with a texture
  kRepetitive,  // an object with a repetitive texture (`texture: repetitive`)
  kUntextured,  // an object or floor region of uniform intensity (`textured: false`)
  kFloor,
  kEdge,  // a depth edge: a neighbouring pixel sees a surface at least 1 px of disparity off
  kTop,   // the horizontal top of an object seen from above (a table top, a seat)
};
const char* SurfaceKindName(SurfaceKind kind);

// The two panoramic intensity images of the omnidirectional stereo (the same cylindrical
// model as sensors.yaml's stereo: the lower viewpoint at the mount's height, the upper one a
// baseline above it), rendered from the world at ImageOptions::scale times the configured
// resolution. Every surface carries a texture fixed in the world (value noise over its 3D
// points, two octaves, per object), so that both viewpoints see the same pattern; objects
// with `textured: false` are uniform; the floor is textured but in `textured: false` floor
// regions. The cameras differ as real
// ones do: image noise, a gain difference, vignetting. Beside the images, the truth the
// matcher is judged by, at the configured (panorama) resolution: each pixel's disparity from
// the geometry and the kind of surface it sees.
struct PanoramaPair {
  cv::Mat lower, upper;     // CV_8UC1, (height x scale) x (width x scale)
  cv::Mat truth_disparity;  // CV_32FC1, panorama resolution, panorama pixels; 0: none
  cv::Mat kind;             // CV_8UC1 SurfaceKind, panorama resolution
};

class PanoramaRenderer {
 public:
  PanoramaRenderer(const RayCaster& caster, const StereoConfig& config, const ImageOptions& options,
                   uint64_t seed);
  // with_truth false: the images only (truth_disparity and kind stay empty).
  PanoramaPair Render(const Pose2& world_T_robot, bool with_truth = true);

  // The stereo configuration of the rendered images: the same geometry at `scale` times
  // the resolution (pixel centres at the panorama's subpixel positions).
  static StereoConfig Scaled(const StereoConfig& config, int scale);

 private:
  // The intensity (0-255, before the camera) of the surface point (x, y, z) of object
  // `object` (-1: the floor).
  double Texture(int object, double x, double y, double z) const;
  void RenderView(const Pose2& world_T_robot, double z_camera, double gain, cv::Mat* image);
  void RenderTruth(const Pose2& world_T_robot, PanoramaPair* pair);
  SurfaceKind Kind(const RayCaster::Hit& hit, const Eigen::Vector2d& p) const;  // p: its point

  const RayCaster& caster_;
  StereoConfig config_;
  stereo::OmniStereoModel model_, fine_;
  ImageOptions options_;
  std::mt19937_64 rng_;
  std::vector<RayCaster::Crossing> crossings_;
};

}  // namespace omninav::sim
