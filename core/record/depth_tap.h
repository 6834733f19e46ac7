#pragma once
// What the depth estimator was given and what it answered, for the mission's log. A
// DepthEstimator decorator sits just in front of the estimator (behind the simulator's stills,
// inside the depth worker pool), so it sees exactly the pixels and poses the depth came from:
// each request's views (as JPEG, each still once) and each result (its status and a decimated
// point cloud of its depth). The mission thread drains the tap into mission.mcap.
//
// Thread contract: a TappedDepthEstimator is called on the pool's workers, one job at a time
// per drone; DepthTap::push* is thread-safe; enable() before the mission, take() from the
// mission thread.

#include <atomic>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/common/pose.h"
#include "core/common/time.h"
#include "core/geometry/camera_model.h"
#include "core/perception/depth_estimator.h"

namespace parallax::record {

struct TappedStill {
  UavId uav = 0;
  std::uint64_t sequence = 0;  // the camera frame's number
  TimePoint stamp;
  std::string jpeg;
};

struct TappedRequest {
  UavId uav = 0;
  std::uint64_t request_id = 0;
  std::uint64_t reference_sequence = 0, other_sequence = 0;
  TimePoint reference_stamp, other_stamp;
  Pose T_W_C_reference = Pose::Identity(), T_W_C_other = Pose::Identity();  // the odometry's, as the estimator got them
  geometry::CameraIntrinsics intrinsics;
  perception::PairKind kind = perception::PairKind::kViewpointPair;
  int frontier_id = -1;
};

struct TappedResult {
  UavId uav = 0;
  std::uint64_t request_id = 0;
  TimePoint reference_stamp;  // the depth is of the scene at the reference view's capture
  perception::DepthStatus status = perception::DepthStatus::kError;
  std::string detail;
  double valid_fraction = 0.0;
  Pose T_W_C = Pose::Identity();
  std::vector<Vec3> points_C;  // surface points in the reference camera's optical frame
  int cloud_stride_px = 1;     // of every n-th pixel of every n-th row, from n/2
};

struct DepthTapBatch {
  std::vector<TappedStill> stills;
  std::vector<TappedRequest> requests;
  std::vector<TappedResult> results;
  bool empty() const { return stills.empty() && requests.empty() && results.empty(); }
};

class DepthTap {
 public:
  /// Off until enabled: a mission that is not recorded pays nothing.
  void enable(int jpeg_quality, int cloud_stride_px);
  bool enabled() const { return enabled_.load(std::memory_order_acquire); }
  int jpegQuality() const { return jpeg_quality_; }
  int cloudStridePx() const { return cloud_stride_px_; }

  void push(TappedStill still);
  void push(TappedRequest request);
  void push(TappedResult result);
  /// Everything pushed since the last call.
  DepthTapBatch take();

 private:
  std::atomic<bool> enabled_{false};
  int jpeg_quality_ = 90;
  int cloud_stride_px_ = 8;
  std::mutex mutex_;
  DepthTapBatch pending_;
};

class TappedDepthEstimator final : public perception::DepthEstimator {
 public:
  TappedDepthEstimator(perception::DepthEstimator& inner, DepthTap& tap, const geometry::CameraIntrinsics& intrinsics)
      : inner_(inner), tap_(tap), intrinsics_(intrinsics) {}
  std::string_view name() const override { return inner_.name(); }
  bool wantsStills() const override { return inner_.wantsStills(); }
  void submit(const perception::DepthRequest& request) override;
  std::vector<perception::DepthResult> takeResults() override;

 private:
  void recordStill(const perception::DepthRequest& request, const perception::PairView& view);

  perception::DepthEstimator& inner_;
  DepthTap& tap_;
  geometry::CameraIntrinsics intrinsics_;
  std::deque<std::uint64_t> recent_stills_;            // frames already in the log (a view serves several requests)
  std::map<std::uint64_t, TimePoint> reference_stamps_;  // request -> its reference view's capture
};

}  // namespace parallax::record
