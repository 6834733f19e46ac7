#pragma once
// The mission the app-level benchmarks fly: 3 drones on the industrial scene, the oracle, the
// default configuration (seed 1), to its end.

#include <filesystem>

#include "app/sim_mission.h"
#include "core/common/yaml_params.h"

namespace parallax::app::bench {

inline AppConfig defaultConfig() {
  return readParams<AppConfig>(
      ParamDocument::fromFile(std::filesystem::path(PARALLAX_BENCH_RESOURCE_DIR) / "config" / "default.yaml"));
}

inline MissionOptions industrialFleet() {
  MissionOptions options;
  options.scene = "industrial";
  options.uavs = 3;
  options.max_sim_time_s = 3600;
  return options;
}

}  // namespace parallax::app::bench
