#pragma once
// The depth source of the mission: given the two frames of a viewpoint pair with their
// estimated camera poses, a depth image for the pair's reference view. Implementations: the
// oracle (drivers/sim: the renderer's depth, for the planner's experiments), the classical
// pair estimator (perception issue), and later a learned estimator on a GPU server. Results
// come back asynchronously, so an implementation may run on worker threads or a remote
// machine; in lockstep runs the oracle answers before the next poll.
//
// Thread contract: submit() and takeResults() are called from one thread (the mission's).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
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

/// Why a drone asked for depth: the request's origin, named once for the log and the GUI.
enum class PairKind : std::uint8_t {
  kViewpointPair,  // a planned pair at a frontier
  kSingleView,     // a planned single view at a frontier (the none ablation)
  kTakeOff,        // the climb's vertical pair
  kLookAround,     // a vertical pair of a look-around scan
  kPeriodic,       // consecutive frames periodic_pair_spacing_m apart
};
inline constexpr std::array<std::pair<std::string_view, PairKind>, 5> kPairKindNames{{
    {"viewpoint pair", PairKind::kViewpointPair},
    {"single view", PairKind::kSingleView},
    {"take-off pair", PairKind::kTakeOff},
    {"look-around pair", PairKind::kLookAround},
    {"periodic pair", PairKind::kPeriodic},
}};

struct DepthRequest {
  std::uint64_t id = 0;
  UavId uav = 0;
  PairView reference;  // the view the depth is for
  PairView other;      // equal frame sequence to `reference` for single views
  PairKind kind = PairKind::kViewpointPair;
  int frontier_id = -1;  // the planned pair's frontier (-1: not at a frontier)
};

/// How a depth request ended. A failure is that request's alone: the mission logs it, counts
/// it by kind (summary.json `depth_failures`) and goes on.
enum class DepthStatus : std::uint8_t {
  kOk,            // depth for the reference view
  kNoDepth,       // the estimator ran; no pixel passed its gates (no parallax, no texture)
  kSingleView,    // one view alone has no depth for this estimator
  kNoImage,       // a view carries no image (or the source no longer holds it)
  kInvalidViews,  // the views do not fit the estimator (sizes differ, or differ from its camera)
  kError,         // the estimator failed (an exception; the detail has its text)
};
inline constexpr std::array<std::pair<std::string_view, DepthStatus>, 6> kDepthStatusNames{{
    {"ok", DepthStatus::kOk},
    {"no_depth", DepthStatus::kNoDepth},
    {"single_view", DepthStatus::kSingleView},
    {"no_image", DepthStatus::kNoImage},
    {"invalid_views", DepthStatus::kInvalidViews},
    {"error", DepthStatus::kError},
}};

struct DepthResult {
  std::uint64_t request_id = 0;
  UavId uav = 0;
  DepthStatus status = DepthStatus::kError;  // set by every estimator
  std::string detail;                   // why not ok
  DepthImage depth;                     // z-depth of the reference view: 0 = no estimate,
                                        // +inf = no surface within range (a free ray)
  Pose T_W_C = Pose::Identity();        // pose to insert with: the reference view's estimate
  double valid_fraction = 0.0;

  bool ok() const { return status == DepthStatus::kOk; }
  /// The failed result of `request`.
  static DepthResult failed(const DepthRequest& request, DepthStatus status, std::string detail) {
    DepthResult r;
    r.request_id = request.id;
    r.uav = request.uav;
    r.T_W_C = request.reference.T_W_C_estimate;
    r.status = status;
    r.detail = std::move(detail);
    return r;
  }
};

class DepthEstimator {
 public:
  virtual ~DepthEstimator() = default;
  virtual std::string_view name() const = 0;
  /// Whether the views must carry the camera's full-resolution stills (VehicleLink::
  /// requestStill) rather than the stream's frames; the oracle, which renders, needs neither.
  virtual bool wantsStills() const { return false; }
  virtual void submit(const DepthRequest& request) = 0;
  /// Results finished since the last call, in submission order per drone.
  virtual std::vector<DepthResult> takeResults() = 0;
};

}  // namespace parallax::perception
