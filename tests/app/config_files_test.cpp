// Every shipped configuration file loads strictly and round-trips (Cartographer's
// configuration_files_test): catches typos and wrongly typed keys in resources/config.

#include <gtest/gtest.h>

#include <filesystem>

#include "app/app_config.h"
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

}  // namespace
}  // namespace parallax::app
