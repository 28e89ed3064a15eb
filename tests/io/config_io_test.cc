#include "omninav/io/config_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"
#include "omninav/io/sensor_config_io.h"

namespace omninav::io {
namespace {

using omninav::testing::SourcePath;

TEST(ConfigIoTest, EveryShippedConfigLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SourcePath("data/config"))) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    if (entry.path().filename() == "sensors.yaml") {
      EXPECT_NO_THROW(LoadSensorConfig(entry.path().string()));
    } else {
      EXPECT_NO_THROW(LoadConfig(entry.path().string()));
    }
    ++loaded;
  }
  EXPECT_GE(loaded, 3);
}

TEST(ConfigIoTest, DefaultYamlHoldsThePapersValues) {
  const Config c = LoadConfig(SourcePath("data/config/default.yaml"));
  EXPECT_DOUBLE_EQ(c.mapping.obstacle_threshold, 0.7);
  EXPECT_DOUBLE_EQ(c.mapping.free_threshold, 0.2);
  EXPECT_EQ(c.mapping.stereo.observation_threshold, 5);
  EXPECT_EQ(c.mapping.lrf.observation_threshold, 1);
  EXPECT_EQ(c.mapping.grid.window_cells, 200);
  EXPECT_DOUBLE_EQ(c.mapping.grid.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(c.mapping.stereo.p_detect_given_occupied, 0.7);
  EXPECT_DOUBLE_EQ(c.mapping.lrf.p_detect_given_free, 0.1);
  EXPECT_EQ(c.mapping.visibility, VisibilityMode::kCell);  // measured best (docs/design.md)
}

TEST(ConfigIoTest, DefaultYamlEqualsTheCompiledDefaults) {
  // default.yaml documents the defaults; it must not drift from the structs.
  const Config from_file = LoadConfig(SourcePath("data/config/default.yaml"));
  EXPECT_EQ(ConfigToYaml(from_file), ConfigToYaml(Config{}));
}

TEST(ConfigIoTest, ASubsetOverridesOnlyWhatItNames) {
  const Config c = ParseConfig("mapping:\n  lrf:\n    observation_threshold: 3\n", "x.yaml");
  EXPECT_EQ(c.mapping.lrf.observation_threshold, 3);
  EXPECT_DOUBLE_EQ(c.mapping.lrf.p_detect_given_occupied, 0.9);
  EXPECT_EQ(c.mapping.stereo.observation_threshold, 5);
}

TEST(ConfigIoTest, UnknownKeyNamesKeyFileAndLine) {
  try {
    ParseConfig("mapping:\n  prior: 0.5\n  obstacle_treshold: 0.8\n", "my.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "my.yaml");
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("unknown key 'mapping.obstacle_treshold'"),
              std::string::npos)
        << e.what();
  }
}

TEST(ConfigIoTest, WrongTypeAndRangeAreErrorsWithTheValue) {
  try {
    ParseConfig("mapping:\n  prior: high\n", "a.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("'high'"), std::string::npos) << e.what();
  }
  try {
    ParseConfig("mapping:\n  stereo:\n    p_detect_given_occupied: 1.5\n", "b.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseConfig("mapping:\n  visibility: sometimes\n", "c.yaml"), InputError);
  EXPECT_THROW(ParseConfig("mapping: [1, 2\n", "d.yaml"), InputError);  // YAML syntax
  // No growth of the free area near the goal would make every cycle progress: never unreachable.
  EXPECT_THROW(ParseConfig("planning:\n  navigation:\n    map_progress_m2: 0\n", "e.yaml"),
               InputError);
}

TEST(ConfigIoTest, WrittenConfigReadsBackEqual) {
  Config c;
  c.mapping.visibility = VisibilityMode::kCell;
  c.mapping.clamp_max = 0.95;
  c.simulator.seed = 42;
  c.simulator.noise = false;
  const Config back = ParseConfig(ConfigToYaml(c), "round.yaml");
  EXPECT_EQ(back.mapping.visibility, VisibilityMode::kCell);
  EXPECT_DOUBLE_EQ(back.mapping.clamp_max, 0.95);
  EXPECT_EQ(back.simulator.seed, 42u);
  EXPECT_FALSE(back.simulator.noise);
}

TEST(ConfigIoTest, MissingFileIsAnIoError) {
  EXPECT_THROW(LoadConfig("/nonexistent/omninav.yaml"), IoError);
}

TEST(ConfigIoTest, EgomotionAndClockSectionsReadDegreesAndCheckRanges) {
  const Config c = ParseConfig(
      "input:\n  clock:\n    backwards_tolerance_s: 0.25\n"
      "egomotion:\n  local_map:\n    enabled: false\n    key_angle_deg: 20\n"
      "  pose_graph:\n    submap_scans: 12\n    closure_window_deg: 45\n",
      "e.yaml");
  EXPECT_DOUBLE_EQ(c.input.clock.backwards_tolerance_s, 0.25);
  EXPECT_FALSE(c.egomotion.estimator.local_map.enabled);
  EXPECT_NEAR(c.egomotion.estimator.local_map.key_angle_rad, 20.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(c.egomotion.pose_graph.submap_scans, 12);
  EXPECT_NEAR(c.egomotion.pose_graph.closure_window_rad, M_PI / 4.0, 1e-12);
  const Config back = ParseConfig(ConfigToYaml(c), "round.yaml");
  EXPECT_NEAR(back.egomotion.estimator.local_map.key_angle_rad,
              c.egomotion.estimator.local_map.key_angle_rad, 1e-9);
  EXPECT_EQ(back.egomotion.pose_graph.submap_scans, 12);
  try {
    ParseConfig("egomotion:\n  pose_graph:\n    closure_min_score: 1.5\n", "f.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("closure_min_score"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseConfig("egomotion:\n  local_map:\n    keys: 3\n", "g.yaml"), InputError);
}

// The estimator's tunables are the configuration's, as mapping's: build, egomotion and
// navigate read them from it (they set none in code).
TEST(ConfigIoTest, TheEstimatorsMethodOdometryAndSectionsAreRead) {
  const Config defaults;
  EXPECT_EQ(defaults.egomotion.estimator.odometry, egomotion::OdometryUse::kAuto);
  const Config c = ParseConfig(
      "egomotion:\n  method: features\n  odometry: fuse\n  estimator:\n"
      "    search_skip_score: 0.7\n    point_to_line:\n      max_distance_m: 0.3\n"
      "    correlative:\n      window_deg: 30\n    odometry_noise:\n"
      "      sigma_theta_deg_per_m: 4\n",
      "h.yaml");
  const egomotion::EstimatorOptions& e = c.egomotion.estimator;
  EXPECT_EQ(e.method, egomotion::Method::kFeatures);
  EXPECT_EQ(e.odometry, egomotion::OdometryUse::kFuse);
  EXPECT_DOUBLE_EQ(e.search_skip_score, 0.7);
  EXPECT_DOUBLE_EQ(e.point_to_line.max_distance_m, 0.3);
  EXPECT_NEAR(e.correlative.window_rad, M_PI / 6.0, 1e-12);
  EXPECT_NEAR(e.odometry_noise.sigma_theta_per_m, 4.0 * M_PI / 180.0, 1e-12);
  const Config back = ParseConfig(ConfigToYaml(c), "round.yaml");
  EXPECT_EQ(back.egomotion.estimator.method, egomotion::Method::kFeatures);
  EXPECT_EQ(back.egomotion.estimator.odometry, egomotion::OdometryUse::kFuse);
  EXPECT_DOUBLE_EQ(back.egomotion.estimator.point_to_line.max_distance_m, 0.3);
  try {
    ParseConfig("egomotion:\n  method: fast\n", "i.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "i.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("'fast' is not one of features, icp, hybrid"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ParseConfig("egomotion:\n  estimator:\n    lines:\n    k: 3\n", "j.yaml"),
               InputError);  // k one level too high: unknown in estimator
}

}  // namespace
}  // namespace omninav::io
