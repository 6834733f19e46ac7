#pragma once
// The room of test::roomScene() as a drone knows it after turning on the spot in its middle:
// frontiers with pairs all around, some dormant. Shared by the planning, fleet and mission
// tests; a dozen renders, so suites build it once.

#include <initializer_list>

#include "core/exploration/exploration_map.h"
#include "drivers/sim/renderer.h"
#include "tests/support/test_scenes.h"

namespace parallax::test {

inline constexpr double kRoomPitch = 0.3;
inline const Vec3 kRoomMiddle(2.5, 2.0, 1.2);

inline geometry::CameraIntrinsics roomCamera() { return geometry::CameraParams{}.intrinsics(); }

/// Turns of six headings at each of `heights` over the room's middle, and the column the
/// take-off climbed through, from `climbed_from_z` to the top height, marked free.
inline exploration::ExplorationMap lookedAroundRoom(std::initializer_list<double> heights = {1.2, 2.2},
                                                    double climbed_from_z = kRoomMiddle.z()) {
  const sim::Scene scene = roomScene();
  sim::EmbreeRenderer renderer(scene, sim::RenderParams{});
  exploration::ExplorationMap map(Vec3(-0.5, -0.5, -0.3), Vec3(6.5, 4.5, 2.8), roomCamera(), kRoomPitch, {});
  double top = climbed_from_z;
  for (const double height : heights) {
    top = std::max(top, height);
    for (const double yaw : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
      const Pose T_W_C = cameraPoseFromBody(Vec3(kRoomMiddle.x(), kRoomMiddle.y(), height), yaw, kRoomPitch);
      DepthImage depth;
      renderer.render(T_W_C, roomCamera(), nullptr, &depth, 0);
      map.integrateDepth(depth, T_W_C, roomCamera());
    }
  }
  // The blind space under the tilted camera, as the take-off and the flight would have known it.
  map.integrateTraversed(Vec3(kRoomMiddle.x(), kRoomMiddle.y(), climbed_from_z), Vec3(kRoomMiddle.x(), kRoomMiddle.y(), top), 1.0);
  return map;
}

}  // namespace parallax::test
