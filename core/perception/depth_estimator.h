#pragma once
// The depth source of the mission: given the two frames of a viewpoint pair with their
// estimated camera poses, a depth image for the pair's reference view. Implementations: the
// oracle (drivers/sim: the renderer's depth, for the planner's experiments), the classical
// pair estimator (perception issue), and later a learned estimator on a GPU server. Results
// come back asynchronously, so an implementation may run on worker threads or a remote
// machine; in lockstep runs the oracle answers before the next poll.
//
// Thread contract: submit() and takeResults() are called from one thread (the mission's).

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/ids.h"
#include "core/common/image.h"
#include "core/common/messages.h"
#include "core/common/pose.h"

namespace parallax::perception {

/// One captured view: the frame and the camera pose the odometry estimated for it.
struct PairView {
  CameraFrame frame;
  Pose T_W_C_estimate = Pose::Identity();
};

struct DepthRequest {
  std::uint64_t id = 0;
  UavId uav = 0;
  PairView reference;  // the view the depth is for
  PairView other;      // equal frame sequence to `reference` for single views
};

struct DepthResult {
  std::uint64_t request_id = 0;
  UavId uav = 0;
  bool ok = false;
  std::string detail;                   // why not ok
  DepthImage depth;                     // z-depth of the reference view: 0 = no estimate,
                                        // +inf = no surface within range (a free ray)
  Pose T_W_C = Pose::Identity();        // pose to insert with: the reference view's estimate
  double valid_fraction = 0.0;
};

class DepthEstimator {
 public:
  virtual ~DepthEstimator() = default;
  virtual std::string_view name() const = 0;
  virtual void submit(const DepthRequest& request) = 0;
  /// Results finished since the last call, in submission order per drone.
  virtual std::vector<DepthResult> takeResults() = 0;
};

}  // namespace parallax::perception
