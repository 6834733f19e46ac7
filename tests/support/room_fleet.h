#pragma once
// Two drones in the room of test::roomScene() as a simulator factory hands them to a
// mission::Mission: links, oracle odometry and depth, the fleet's map and each drone's own.

#include <memory>
#include <vector>

#include "core/exploration/exploration_map.h"
#include "core/mission/mission.h"
#include "drivers/sim/oracle_perception.h"
#include "drivers/sim/sim_world.h"
#include "tests/support/test_scenes.h"

namespace parallax::test {

inline constexpr int kDrones = 2;
inline const Duration kPhysicsStep = fromSeconds(0.005);

inline sim::SimParams landed() {
  sim::SimParams p;
  p.sensors.stream_images = false;  // the oracle needs no images
  return p;
}

/// The simulator's side of two drones, owned here as a factory owns them.
struct TwoDronesInTheRoom {
  SimClock clock;
  sim::SimWorld world{test::roomScene(), landed(), kDrones};
  std::vector<std::unique_ptr<sim::SimLink>> links;
  std::vector<std::unique_ptr<sim::OracleOdometry>> odometry;
  std::vector<std::unique_ptr<sim::OracleDepthEstimator>> depth;
  std::vector<std::unique_ptr<exploration::ExplorationMap>> own_maps;
  exploration::ExplorationMap map = newMap();

  TwoDronesInTheRoom() {
    for (int k = 0; k < kDrones; ++k) {
      links.push_back(std::make_unique<sim::SimLink>(world, k));
      odometry.push_back(std::make_unique<sim::OracleOdometry>(world, k, sim::OracleOdometryParams{}));
      depth.push_back(std::make_unique<sim::OracleDepthEstimator>(world, sim::OracleDepthParams{}));
      own_maps.push_back(std::make_unique<exploration::ExplorationMap>(newMap()));
    }
  }
  exploration::ExplorationMap newMap() const {
    return exploration::ExplorationMap(Vec3(-0.5, -0.5, -0.3), Vec3(6.5, 4.5, 2.8), world.cameraIntrinsics(),
                                       world.gimbalPitchDownRad(), {});
  }
  std::vector<mission::MissionDrone> drones(bool with_own_maps = false) {
    std::vector<mission::MissionDrone> out;
    for (int k = 0; k < kDrones; ++k) {
      const auto i = static_cast<std::size_t>(k);
      out.push_back({links[i].get(), odometry[i].get(), depth[i].get(), with_own_maps ? own_maps[i].get() : nullptr});
    }
    return out;
  }
};

}  // namespace parallax::test
