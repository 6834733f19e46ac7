#pragma once
// What one drone's depth does to its map: the pairs it sends for depth (DepthRequests), each
// answer written into the map and stamped into the pose-error margin, the map rebuilt after
// the odometry's loop closures (MapWriter), and the space of the drone's own body kept free.
// Depth from pairs carves free space only along the rays of matched pixels, so the space around
// the drone may stay unknown; and a pair's depth may put a stray surface where the drone now
// hovers (its second view is in the first one's image): left there, it could not plan away.
//
// Thread contract: thread-compatible; the agent owns it (and the map it writes, on its thread).

#include <cstddef>
#include <functional>
#include <optional>

#include "core/exploration/map_writer.h"
#include "core/mission/agent_workspace.h"
#include "core/mission/depth_requests.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class AgentMapping {
 public:
  AgentMapping(VehicleLink& link, perception::Odometry& odometry, perception::DepthEstimator& depth,
               const geometry::CameraIntrinsics& intrinsics, AgentWorkspace& workspace);

  /// Sends a pair for depth; a viewpoint pair or single view is the current target's.
  void send(TimePoint now, const perception::PairView& reference, const perception::PairView& other, perception::PairKind kind);
  /// Sends the pairs whose stills came and writes every answer into the map.
  void integrate(TimePoint now);
  /// The odometry's loop closures since the last call: the kept inputs corrected, the map
  /// rebuilt, the flight moved with the estimate. True when the map was rebuilt.
  bool followLoopClosures(TimePoint now);
  /// The column the drone climbed through at take-off, from `home` to `top`: free, though no
  /// camera looked at it.
  void writeClimb(const Vec3& home, const Vec3& top, TimePoint stamp);
  /// Every tick in the air: the body's space free.
  void markBodySpace(const perception::OdometryEstimate& est);
  /// Fleet: called with every depth image written into the map (map sharing).
  void setDepthListener(std::function<void(const perception::DepthResult&)> listener) { depth_listener_ = std::move(listener); }

 private:
  perception::Odometry& odometry_;
  geometry::CameraIntrinsics intrinsics_;
  AgentWorkspace& ws_;
  exploration::MapWriter writer_;
  DepthRequests requests_;
  std::function<void(const perception::DepthResult&)> depth_listener_;
  std::size_t loops_seen_ = 0;
  bool clear_body_pending_ = false;  // a depth image came in since the body space was last cleared
  std::optional<Vec3> last_body_mark_;
};

}  // namespace parallax::mission
