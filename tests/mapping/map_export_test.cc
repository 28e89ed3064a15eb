#include "omninav/mapping/map_export.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <opencv2/imgcodecs.hpp>

#include "helpers/test_helpers.h"
#include "omninav/io/map_server.h"
#include "omninav/mapping/height_tree.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/viz/map_panel.h"

namespace omninav::mapping {
namespace {

using omninav::testing::Box;
using omninav::testing::TempDir;

// A map of three noise-free stereo frames and LRF scans of a wall 3 m ahead.
std::unique_ptr<MapBuilder> WallMap() {
  sim::World world;
  world.objects = {Box(3.05, 0.0, 0.1, 10.0, 0.0, 2.5)};
  const sim::RayCaster caster(world);
  SimulatorOptions exact;
  exact.noise = false;
  SensorConfig sensors;
  MappingOptions options;
  options.stereo_free_sight_height_m = 0.0;  // the paper's free space: the cells at 1.5 m free
  auto map = std::make_unique<MapBuilder>(options, sensors);
  sim::StereoSimulator stereo(caster, sensors.stereo, exact, 1);
  sim::LrfSimulator lrf(caster, sensors.lrf, exact, 1);
  for (int i = 0; i < 3; ++i) {
    map->InsertStereo(stereo.Frame(0.1 * i, Pose2()).disparity, Pose2());
    map->InsertScan(lrf.Scan(0.1 * i, Pose2()), Pose2());
  }
  map->Finish();
  return map;
}

TEST(MapExportTest, OctreeReadsBackWithOctomap) {
  TempDir dir;
  const auto map = WallMap();
  WriteOctree(*map, dir / "map.bt");
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(dir / "map.bt"));
  EXPECT_DOUBLE_EQ(back.getResolution(), 0.05);
  EXPECT_EQ(back.size(), map->octree().ToOcTree()->size());
  const octomap::OcTreeNode* wall = back.search(3.025, 0.025, 0.525);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(back.isNodeOccupied(wall));
}

TEST(MapExportTest, ObstacleCloudReadsBackWithPcl) {
  TempDir dir;
  const auto map = WallMap();
  WriteObstacleCloud(*map, dir / "obstacles.pcd");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(dir / "obstacles.pcd", cloud), 0);
  long voxels = 0;
  const HeightOcTree& tree = map->octree();
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) voxels += std::lround(std::pow(it.getSize() / 0.05, 3));
  }
  EXPECT_EQ(static_cast<long>(cloud.size()), voxels);
  ASSERT_GT(cloud.size(), 100u);
  for (const auto& p : cloud) {
    EXPECT_GT(p.z, 0.05f);
    EXPECT_LT(p.z, 1.1f);
  }
}

TEST(MapExportTest, LayersFollowTheMapServerConventions) {
  TempDir dir;
  const auto map = WallMap();
  const CellBox block = ExportBounds(*map);
  WriteLayers(*map, block, dir.path());
  const io::GrayMap free = io::ReadMapServer(dir / "freespace.yaml");
  EXPECT_EQ(free.width, block.width());
  EXPECT_DOUBLE_EQ(free.origin_x_m, block.min.x * 0.05);
  const cv::Mat pgm = cv::imread(dir / "freespace.pgm", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(pgm.cols, block.width());
  auto pixel = [&](const cv::Mat& img, double x, double y) {
    const CellIndex c = WorldToCell({x, y}, 0.05);
    return img.at<uint8_t>(block.max.y - c.y, c.x - block.min.x);
  };
  EXPECT_EQ(pixel(pgm, 1.5, 0.01), 254);  // free for both sensors (stereo 0.07, LRF 0.02)
  EXPECT_EQ(pixel(pgm, 3.025, 0.01), 0);  // the wall
  const cv::Mat lrf = cv::imread(dir / "lrf.pgm", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(pixel(lrf, 1.5, 0.01), std::lround(254 * (1 - 0.02)));  // clamped at 0.02
  EXPECT_EQ(pixel(lrf, -1.0, 3.0), 205);  // behind the LRF: never observed
  const cv::Mat heights = cv::imread(dir / "height_mean.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(heights.depth(), CV_16U);
  const CellIndex w = WorldToCell({3.025, 0.01}, 0.05);
  EXPECT_EQ(heights.at<uint16_t>(block.max.y - w.y, w.x - block.min.x), 1075);  // mm
}

TEST(MapExportTest, PanelShowsThreeMapsSideBySide) {
  TempDir dir;
  const auto map = WallMap();
  const CellBox block = ExportBounds(*map);
  viz::WritePanel(dir / "panel.png", *map, block, Pose2());
  const cv::Mat panel = cv::imread(dir / "panel.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(panel.empty());
  EXPECT_EQ(panel.cols, 3 * 2 * block.width() + 2 * 6);
  EXPECT_EQ(panel.rows, 2 * block.height() + 24);
}

}  // namespace
}  // namespace omninav::mapping
