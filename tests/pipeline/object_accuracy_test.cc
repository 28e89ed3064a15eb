// `omninav build`'s breakdown of the false-free cells by the simulated world's objects.

#include "pipeline/object_accuracy.h"

#include <gtest/gtest.h>

#include "helpers/test_helpers.h"

namespace omninav::pipeline {
namespace {

using omninav::testing::Box;

// One LRF beam along y = 0.025 m frees the cells x 0-2.95 m of the row y 0-0.05 m. A thin box
// across that row (x 0.9-1.1 m) is freed on its four cells; a box the map never observed, and
// a shelf above the robot (not in the truth map), are not listed.
TEST(ObjectsFreedTest, AnObjectTheMapFreesIsListedWithItsCells) {
  SensorConfig sensors;
  sensors.has_stereo = false;
  sensors.lrf.mount = Mount{0.0, 0.0, 0.35, 0.0};
  sensors.lrf.angle_min_rad = 0.0;
  sensors.lrf.beams = 1;
  mapping::MapBuilder map(MappingOptions{}, sensors);
  map.InsertScan(LaserRecord{0.0, {3.0}}, Pose2(0.025, 0.025, 0.0));
  sim::World world;
  world.objects = {Box(5.0, 5.0, 0.2, 0.2, 0.0, 1.0), Box(1.0, 0.025, 0.2, 0.04, 0.0, 1.0),
                   Box(2.0, 0.025, 0.2, 0.04, 1.5, 2.0)};
  world.objects[1].source_line = 7;
  const std::vector<ObjectFreed> freed = ObjectsFreed(world, map, sensors.robot.height_m);
  ASSERT_EQ(freed.size(), 1u);
  EXPECT_EQ(freed[0].index, 1);
  EXPECT_EQ(freed[0].observed, 4);
  EXPECT_EQ(freed[0].free, 4);
  EXPECT_EQ(Describe(freed[0]), "box (1.00, 0.03) z 0.00-1.00, world line 7: 4 of 4 cells free");
}

}  // namespace
}  // namespace omninav::pipeline
