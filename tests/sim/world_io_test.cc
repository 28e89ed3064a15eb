#include "omninav/sim/world_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"

namespace omninav::sim {
namespace {

const char* kExample = R"(name: lab
objects:
  - {type: box, center: [2.0, 1.0], size: [1.2, 0.8], z: [0.68, 0.72], yaw: 0.0, textured: true}
  - {type: cylinder, center: [1.45, 0.65], radius: 0.02, z: [0.0, 0.68], textured: true}
  - {type: box, center: [4.0, -1.0], size: [0.05, 2.0], z: [0.0, 1.8], textured: false}
robot:
  start: [0.0, 0.0, 0.0]
  goal: [12.0, 3.0]
  path: [[1.0, 0.0], [3.0, 2.0]]
)";

TEST(WorldIoTest, ReadsTheDocumentedExample) {
  const World w = ParseWorld(kExample, "lab.yaml");
  EXPECT_EQ(w.name, "lab");
  ASSERT_EQ(w.objects.size(), 3u);
  EXPECT_EQ(w.objects[0].type, WorldObject::Type::kBox);
  EXPECT_DOUBLE_EQ(w.objects[0].z_min_m, 0.68);
  EXPECT_DOUBLE_EQ(w.objects[0].size.y(), 0.8);
  EXPECT_EQ(w.objects[1].type, WorldObject::Type::kCylinder);
  EXPECT_DOUBLE_EQ(w.objects[1].radius_m, 0.02);
  EXPECT_FALSE(w.objects[2].textured);
  EXPECT_EQ(w.objects[2].source_line, 5);
  ASSERT_TRUE(w.goal.has_value());
  EXPECT_DOUBLE_EQ(w.goal->x(), 12.0);
  ASSERT_EQ(w.path.size(), 2u);
  EXPECT_DOUBLE_EQ(w.path[1].y(), 2.0);
  EXPECT_DOUBLE_EQ(w.look_around_rad, 0.0);
  const World turning = ParseWorld(std::string(kExample) + "  look_around: true\n", "lab.yaml");
  EXPECT_NEAR(turning.look_around_rad, 2 * M_PI, 1e-12);
}

TEST(WorldIoTest, EveryBundledWorldLoads) {
  int n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(omninav::testing::SourcePath("data/worlds"))) {
    SCOPED_TRACE(e.path().string());
    const World w = LoadWorld(e.path().string());
    EXPECT_FALSE(w.objects.empty());
    EXPECT_FALSE(w.path.empty());
    EXPECT_TRUE(w.goal.has_value());
    ++n;
  }
  EXPECT_EQ(n, 4);
}

TEST(WorldIoTest, DegenerateObjectsAreRejectedWithTheirLine) {
  const std::string head = "objects:\n";
  struct Case {
    const char* object;
    const char* message;
  };
  const Case cases[] = {
      {"  - {type: box, center: [0, 0], size: [0.0, 1.0], z: [0, 1]}", "size > 0"},
      {"  - {type: cylinder, center: [0, 0], radius: -0.1, z: [0, 1]}", "must be > 0"},
      {"  - {type: box, center: [0, 0], size: [1, 1], z: [1.0, 1.0]}", "z_min < z_max"},
      {"  - {type: cone, center: [0, 0], z: [0, 1]}", "'cone' is not one of box, cylinder"},
      {"  - {type: box, center: [0, 0], size: [1, 1], z: [0, 1], colour: red}",
       "unknown key 'objects[0].colour'"},
      {"  - {type: box, size: [1, 1], z: [0, 1]}", "missing key 'objects[0].center'"},
      {"  - {type: box, center: [0, 0], size: [1, 1], z: [0, 1], texture: stripes}",
       "'stripes' is not one of noise, repetitive"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.object);
    try {
      ParseWorld(head + c.object + "\n", "w.yaml");
      FAIL();
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2);
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

TEST(WorldIoTest, FloorRegionsAreReadAndABadOneNamedByItsLine) {
  const World w = ParseWorld(std::string(kExample) +
                                 "floor:\n"
                                 "  - {center: [3.0, 0.5], size: [2.0, 1.0], yaw: 0.5}\n",
                             "lab.yaml");
  ASSERT_EQ(w.floor.size(), 1u);
  EXPECT_FALSE(w.floor[0].textured);  // a floor region is plain unless it says otherwise
  EXPECT_EQ(w.floor[0].source_line, 11);
  EXPECT_TRUE(w.floor[0].Contains({3.0, 0.5}));
  EXPECT_TRUE(w.floor[0].Contains({3.0 + 0.9 * std::cos(0.5), 0.5 + 0.9 * std::sin(0.5)}));
  EXPECT_FALSE(w.floor[0].Contains({3.9, 0.5 - 0.45}));  // inside unrotated, outside rotated
  try {
    ParseWorld("objects: []\nfloor:\n  - {center: [0, 0], size: [1.0, -1.0]}\n", "w.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("size > 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omninav::sim
