#include "omninav/io/map_server.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "helpers/test_helpers.h"

namespace omninav::io {
namespace {

using omninav::testing::ReadText;
using omninav::testing::TempDir;

TEST(MapServerTest, WritesPgmAndYamlThatOpenCvAndTheReaderAgreeOn) {
  TempDir dir;
  GrayMap map(4, 3, 0.05, -1.0, 2.5, GrayMap::kUnknown);
  map.cell(0, 0) = GrayMap::kOccupied;  // bottom-left cell
  map.cell(3, 2) = GrayMap::kFree;      // top-right cell
  WriteMapServer(dir / "m", map);

  const cv::Mat img = cv::imread(dir / "m.pgm", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 4);
  EXPECT_EQ(img.rows, 3);
  EXPECT_EQ(img.at<uint8_t>(2, 0), 0);    // bottom row of the image is the lowest y
  EXPECT_EQ(img.at<uint8_t>(0, 3), 254);  // top row is the highest y
  EXPECT_EQ(img.at<uint8_t>(1, 1), 205);

  const std::string yaml = ReadText(dir / "m.yaml");
  EXPECT_NE(yaml.find("image: m.pgm"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.05"), std::string::npos);
  EXPECT_NE(yaml.find("origin: [-1, 2.5, 0.0]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("occupied_thresh: 0.65"), std::string::npos);
  EXPECT_NE(yaml.find("free_thresh: 0.196"), std::string::npos);

  const GrayMap back = ReadMapServer(dir / "m.yaml");
  EXPECT_EQ(back.width, 4);
  EXPECT_DOUBLE_EQ(back.origin_x_m, -1.0);
  EXPECT_DOUBLE_EQ(back.origin_y_m, 2.5);
  EXPECT_EQ(back.data, map.data);
}

}  // namespace
}  // namespace omninav::io
