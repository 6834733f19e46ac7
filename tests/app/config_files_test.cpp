// Every shipped configuration file loads strictly and round-trips (Cartographer's
// configuration_files_test): catches typos and wrongly typed keys in resources/config.

#include <gtest/gtest.h>

#include <filesystem>

#include "app/app_config.h"
#include "core/common/errors.h"
#include "core/common/yaml_params.h"

namespace parallax::app {
namespace {

TEST(ConfigFilesTest, EveryShippedConfigLoadsAndRoundTrips) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(PARALLAX_TEST_RESOURCE_DIR) / "config")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const AppConfig config = readParams<AppConfig>(ParamDocument::fromFile(entry.path()));
    const std::string text = writeParams(config);
    const AppConfig again = readParams<AppConfig>(ParamDocument::fromString(text));
    EXPECT_EQ(writeParams(again), text) << entry.path();
  }
  EXPECT_GE(files, 1);
}

TEST(ConfigFilesTest, DefaultsMatchTheStructDefaults) {
  const AppConfig from_file = readParams<AppConfig>(
      ParamDocument::fromFile(std::filesystem::path(PARALLAX_TEST_RESOURCE_DIR) / "config" / "default.yaml"));
  EXPECT_EQ(writeParams(from_file), writeParams(AppConfig{}))
      << "resources/config/default.yaml and the parameter structs disagree";
}

TEST(ConfigFilesTest, APoseErrorMarginWidensEveryClearanceFromMappedSurfaces) {
  AppConfig config;
  const AppConfig before = config;
  widenClearances(config, 0.15);
  EXPECT_DOUBLE_EQ(config.exploration.pairs.clearance_m, before.exploration.pairs.clearance_m + 0.15);
  EXPECT_DOUBLE_EQ(config.agent.planner.trajectory.clearance_m, before.agent.planner.trajectory.clearance_m + 0.15);
  EXPECT_DOUBLE_EQ(config.agent.planner.trajectory.astar.clearance_m, before.agent.planner.trajectory.astar.clearance_m + 0.15);
  EXPECT_DOUBLE_EQ(config.agent.planner.check.min_clearance_m, before.agent.planner.check.min_clearance_m + 0.15);
  // The margins to unknown space are not a pose error's: they stay.
  EXPECT_DOUBLE_EQ(config.agent.planner.check.unknown_clearance_m, before.agent.planner.check.unknown_clearance_m);
  EXPECT_NO_THROW(validateParams(config));
  config.perception.pose_error_margin_m = -0.1;
  EXPECT_THROW(validateParams(config), ConfigError);
}

TEST(ConfigFilesTest, PerSurfaceMarginsLeaveTheTrajectoryClearancesToTheAgent) {
  AppConfig config;
  const AppConfig before = config;
  ASSERT_EQ(config.perception.pose_margin, PoseMarginMode::kPerSurface);
  keepClearOnEstimatedPoses(config);
  EXPECT_TRUE(config.agent.pose_margin.enabled);
  EXPECT_DOUBLE_EQ(config.exploration.pairs.clearance_m, before.exploration.pairs.clearance_m + config.perception.pose_error_margin_m);
  EXPECT_DOUBLE_EQ(config.agent.planner.check.min_clearance_m, before.agent.planner.check.min_clearance_m);
  EXPECT_DOUBLE_EQ(config.agent.planner.trajectory.astar.clearance_m, before.agent.planner.trajectory.astar.clearance_m);
  config = before;
  config.perception.pose_margin = PoseMarginMode::kFixed;
  keepClearOnEstimatedPoses(config);
  EXPECT_FALSE(config.agent.pose_margin.enabled);
  EXPECT_DOUBLE_EQ(config.agent.planner.check.min_clearance_m, before.agent.planner.check.min_clearance_m + config.perception.pose_error_margin_m);
}

}  // namespace
}  // namespace parallax::app
