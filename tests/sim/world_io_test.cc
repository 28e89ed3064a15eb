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
  EXPECT_EQ(n, 5);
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

TEST(WorldIoTest, WalkersAreReadAndABadOneNamedByItsLine) {
  const World w =
      ParseWorld(std::string(kExample) +
                     "walkers:\n"
                     "  - {path: [[0, 0], [4, 0]], speed: 2.0, pause: 1.0, start: 3.0}\n"
                     "  - {path: [[0, 0], [2, 0], [2, 2]], loop: true, radius: 0.3}\n",
                 "lab.yaml");
  ASSERT_EQ(w.walkers.size(), 2u);
  EXPECT_EQ(w.walkers[0].source_line, 11);
  EXPECT_DOUBLE_EQ(w.walkers[0].speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(w.walkers[1].radius_m, 0.3);
  EXPECT_DOUBLE_EQ(w.walkers[1].height_m, 1.7);
  EXPECT_TRUE(w.walkers[1].loop);
  const struct {
    const char* walker;
    const char* message;
  } cases[] = {
      {"  - {path: [[0, 0]]}", "at least 2 [x, y] waypoints"},
      {"  - {path: [[0, 0], [1, 0]], speed: 0}", "must be > 0"},
      {"  - {path: [[0, 0], [1]]}", "'walkers[0].path[1]': expected [x, y]"},
      {"  - {speed: 1.0}", "missing key 'walkers[0].path'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.walker);
    try {
      ParseWorld(std::string("objects: []\nwalkers:\n") + c.walker + "\n", "w.yaml");
      FAIL();
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 3);
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

// There and back at 2 m/s over 4 m, a second's pause at each end, after standing 3 s.
TEST(WalkerTest, WalksThereAndBackPausingAtTheEnds) {
  Walker w;
  w.path = {{0.0, 0.0}, {4.0, 0.0}};
  w.speed_mps = 2.0;
  w.pause_s = 1.0;
  w.start_s = 3.0;
  EXPECT_NEAR(w.At(0.0).x(), 0.0, 1e-12);
  EXPECT_NEAR(w.At(3.0).x(), 0.0, 1e-12);
  EXPECT_NEAR(w.At(4.0).x(), 2.0, 1e-12);   // walking out
  EXPECT_NEAR(w.At(5.5).x(), 4.0, 1e-12);   // paused at the far end (5 to 6 s)
  EXPECT_NEAR(w.At(7.0).x(), 2.0, 1e-12);   // walking back
  EXPECT_NEAR(w.At(8.5).x(), 0.0, 1e-12);   // paused at the start (8 to 9 s)
  EXPECT_NEAR(w.At(10.0).x(), 2.0, 1e-12);  // and out again: a 6 s cycle
  Walker round = w;
  round.path = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}};
  round.loop = true;
  round.pause_s = 0.0;
  round.start_s = 0.0;
  EXPECT_NEAR((round.At(1.5) - Eigen::Vector2d(2.0, 1.0)).norm(), 0.0, 1e-12);
  const double back = (4.0 + std::sqrt(8.0)) / 2.0;  // the closing leg ends at the start
  EXPECT_NEAR(round.At(back - 1e-9).norm(), 0.0, 1e-6);
  EXPECT_NEAR((round.At(back + 0.5) - Eigen::Vector2d(1.0, 0.0)).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace omninav::sim
