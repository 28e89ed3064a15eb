#include "omninav/mapping/map_export.h"

#include "omninav/mapping/voxels.h"

#include <fcntl.h>
#include <unistd.h>

#include <octomap/OcTree.h>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <unistd.h>
#include "omninav/mapping/height_tree.h"

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/stereo/disparity_cloud.h"

namespace fs = std::filesystem;

namespace omninav::mapping {
namespace {

// The image of `block`, unknown everywhere.
io::GrayMap BlankImage(const MapBuilder& map, const CellBox& block) {
  const double res = map.options().grid.resolution_m;
  return io::GrayMap(block.width(), block.height(), res, block.min.x * res, block.min.y * res,
                     io::GrayMap::kUnknown);
}

template <typename F>
io::GrayMap Render(const MapBuilder& map, const CellBox& block, F&& value) {
  io::GrayMap img = BlankImage(map, block);
  for (int iy = 0; iy < block.height(); ++iy) {
    for (int ix = 0; ix < block.width(); ++ix) {
      img.cell(ix, iy) = value(CellIndex{block.min.x + ix, block.min.y + iy});
    }
  }
  return img;
}

uint8_t ProbabilityValue(double p, bool touched) {
  if (!touched) return io::GrayMap::kUnknown;
  return static_cast<uint8_t>(std::lround(254.0 * (1.0 - p)));
}

// Renames `tmp` to `path`, removing `tmp` when that fails.
void MoveIntoPlace(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(path, "cannot write");
  }
}

}  // namespace

CellBox ExportBounds(const MapBuilder& map) { return map.ExploredBounds(); }

io::GrayMap FreeSpaceImage(const MapBuilder& map, const CellBox& block) {
  io::GrayMap img = BlankImage(map, block);
  map.ForEachObserved(block, [&](const CellIndex& c, const OccupancyMap::Classes& k) {
    img.cell(c.x - block.min.x, c.y - block.min.y) =
        k.free ? io::GrayMap::kFree : io::GrayMap::kOccupied;
  });
  return img;
}

io::GrayMap StereoImage(const MapBuilder& map, const CellBox& block) {
  return Render(map, block, [&](const CellIndex& c) {
    return ProbabilityValue(map.StereoProbability(c), map.layers(c).stereo.touched);
  });
}

io::GrayMap LrfImage(const MapBuilder& map, const CellBox& block) {
  return Render(map, block, [&](const CellIndex& c) {
    return ProbabilityValue(map.LrfProbability(c), map.layers(c).lrf.touched);
  });
}

void WriteOctree(const MapBuilder& map, const std::string& path) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  // Debian's OctoMap is built with its debug messages on: writing prints " done." on
  // stderr, in the middle of the tool's progress. Silence stderr for the call.
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);
  const bool ok = map.octree().ToOcTree()->writeBinaryConst(tmp);
  std::fflush(stderr);
  if (saved >= 0) {
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
  }
  if (null >= 0) ::close(null);
  if (!ok) {
    std::remove(tmp.c_str());
    throw IoError(path, "cannot write the OcTree");
  }
  MoveIntoPlace(tmp, path);
}

namespace {

void SaveCloud(pcl::PointCloud<pcl::PointXYZ>* cloud, const std::string& path) {
  // An empty cloud (an LRF-only log has no obstacle voxels) is an answer, not a warning.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  cloud->width = static_cast<uint32_t>(cloud->size());
  cloud->height = 1;
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  if (cloud->empty() || pcl::io::savePCDFileBinaryCompressed(tmp, *cloud) != 0) {
    // PCL refuses to write an empty cloud in binary form; an ASCII header with no points is
    // still a valid PCD.
    if (!cloud->empty() || pcl::io::savePCDFileASCII(tmp, *cloud) != 0) {
      std::remove(tmp.c_str());
      throw IoError(path, "cannot write the PCD");
    }
  }
  MoveIntoPlace(tmp, path);
}

}  // namespace

void WriteFrameCloud(const SensorConfig& sensors, const DisparityImage& image,
                     const Pose2& world_T_robot, const std::string& path) {
  const stereo::OmniStereoModel model(sensors.stereo);
  stereo::StereoPoints points;
  stereo::ReprojectDisparity(image, model, &points);
  pcl::PointCloud<pcl::PointXYZ> world;
  stereo::RobotToWorld(points.cloud, world_T_robot, &world);
  SaveCloud(&world, path);
}

void WriteObstacleCloud(const MapBuilder& map, const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const HeightOcTree& tree = map.octree();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    ForEachVoxel(
        it.getCoordinate(), it.getSize(), tree.getResolution(),
        [&](const octomap::point3d& p) { cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z())); });
  }
  SaveCloud(&cloud, path);
}

void WriteLayers(const MapBuilder& map, const CellBox& block, const std::string& dir) {
  const fs::path d(dir);
  io::WriteMapServer((d / "freespace").string(), FreeSpaceImage(map, block));
  io::WriteMapServer((d / "lrf").string(), LrfImage(map, block));
  if (!map.stereo_present()) return;  // an LRF-only log: no stereo layer, no heights
  io::WriteMapServer((d / "stereo").string(), StereoImage(map, block));

  // Height mean, 16-bit millimetres (0 = nothing observed), row 0 = top like the PGMs.
  const double res = map.options().grid.resolution_m;
  cv::Mat heights(block.height(), block.width(), CV_16UC1, cv::Scalar(0));
  for (int iy = 0; iy < block.height(); ++iy) {
    for (int ix = 0; ix < block.width(); ++ix) {
      const HeightStats& h = map.heights({block.min.x + ix, block.min.y + iy});
      if (h.n == 0) continue;
      heights.at<uint16_t>(block.height() - 1 - iy, ix) =
          static_cast<uint16_t>(std::clamp(std::lround(h.mean_m * 1000.0), 1L, 65535L));
    }
  }
  std::vector<uint8_t> png;
  cv::imencode(".png", heights, png);
  io::WriteFileAtomic((d / "height_mean.png").string(), std::string(png.begin(), png.end()));
  std::ostringstream yaml;
  yaml.precision(10);
  yaml << "# mean obstacle height per cell (Sec. III), 16-bit PNG\n"
       << "image: height_mean.png\n"
       << "resolution: " << res << "\n"
       << "origin: [" << block.min.x * res << ", " << block.min.y * res << ", 0.0]\n"
       << "value_scale: 0.001   # metres per PNG unit; 0 = no height observed\n";
  io::WriteFileAtomic((d / "height_mean.yaml").string(), yaml.str());
}

}  // namespace omninav::mapping
