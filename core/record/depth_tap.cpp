#include "core/record/depth_tap.h"

#include <algorithm>
#include <cmath>

#include "core/record/image_io.h"

namespace parallax::record {
namespace {
// Enough to remember the views of the requests in flight; older frames are not asked again.
constexpr std::size_t kRecentStills = 64;
}  // namespace

void DepthTap::enable(int jpeg_quality, int cloud_stride_px) {
  jpeg_quality_ = jpeg_quality;
  cloud_stride_px_ = cloud_stride_px;
  enabled_.store(true, std::memory_order_release);
}

void DepthTap::push(TappedStill still) {
  std::lock_guard lock(mutex_);
  pending_.stills.push_back(std::move(still));
}

void DepthTap::push(TappedRequest request) {
  std::lock_guard lock(mutex_);
  pending_.requests.push_back(std::move(request));
}

void DepthTap::push(TappedResult result) {
  std::lock_guard lock(mutex_);
  pending_.results.push_back(std::move(result));
}

DepthTapBatch DepthTap::take() {
  std::lock_guard lock(mutex_);
  DepthTapBatch out;
  std::swap(out, pending_);
  return out;
}

void TappedDepthEstimator::recordStill(const perception::DepthRequest& request, const perception::PairView& view) {
  if (!view.frame.rgb || view.frame.rgb->empty()) return;  // the oracle's missions carry no images
  if (std::find(recent_stills_.begin(), recent_stills_.end(), view.frame.sequence) != recent_stills_.end()) return;
  recent_stills_.push_back(view.frame.sequence);
  if (recent_stills_.size() > kRecentStills) recent_stills_.pop_front();
  tap_.push(TappedStill{request.uav, view.frame.sequence, view.frame.stamp, encodeJpeg(*view.frame.rgb, tap_.jpegQuality())});
}

void TappedDepthEstimator::submit(const perception::DepthRequest& request) {
  if (tap_.enabled()) {
    recordStill(request, request.reference);
    recordStill(request, request.other);
    TappedRequest r;
    r.uav = request.uav;
    r.request_id = request.id;
    r.reference_sequence = request.reference.frame.sequence;
    r.other_sequence = request.other.frame.sequence;
    r.reference_stamp = request.reference.frame.stamp;
    r.other_stamp = request.other.frame.stamp;
    r.T_W_C_reference = request.reference.T_W_C_estimate;
    r.T_W_C_other = request.other.T_W_C_estimate;
    r.intrinsics = intrinsics_;
    r.kind = request.kind;
    r.frontier_id = request.frontier_id;
    tap_.push(std::move(r));
    reference_stamps_[request.id] = request.reference.frame.stamp;
  }
  inner_.submit(request);
}

std::vector<perception::DepthResult> TappedDepthEstimator::takeResults() {
  std::vector<perception::DepthResult> results = inner_.takeResults();
  if (!tap_.enabled()) return results;
  const geometry::PinholeCamera camera(intrinsics_);
  const int stride = tap_.cloudStridePx();
  for (const perception::DepthResult& r : results) {
    TappedResult t;
    t.uav = r.uav;
    t.request_id = r.request_id;
    if (const auto s = reference_stamps_.find(r.request_id); s != reference_stamps_.end()) {
      t.reference_stamp = s->second;
      reference_stamps_.erase(s);
    }
    t.status = r.status;
    t.detail = r.detail;
    t.valid_fraction = r.valid_fraction;
    t.T_W_C = r.T_W_C;
    t.cloud_stride_px = stride;
    // A depth of another size than the camera's (none today) is left out rather than misread.
    if (r.ok() && r.depth.width() == intrinsics_.width && r.depth.height() == intrinsics_.height) {
      for (int y = stride / 2; y < r.depth.height(); y += stride) {
        for (int x = stride / 2; x < r.depth.width(); x += stride) {
          const float z = r.depth.at(x, y);
          if (z > 0.0f && std::isfinite(z)) t.points_C.push_back(camera.backProject(x, y, z));
        }
      }
    }
    tap_.push(std::move(t));
  }
  return results;
}

}  // namespace parallax::record
