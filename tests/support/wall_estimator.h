#pragma once
// A depth estimator for tests of what a drone does with depth: it remembers every request and
// answers each at once with a wall 2 m ahead, or fails it (kNoDepth) while `fail` is set.

#include <utility>
#include <vector>

#include "core/perception/depth_estimator.h"

namespace parallax::test {

class WallEstimator final : public perception::DepthEstimator {
 public:
  /// Depth images of `width` x `height` (the camera the test's map writer uses).
  WallEstimator(int width, int height) : width_(width), height_(height) {}
  std::string_view name() const override { return "wall"; }
  bool wantsStills() const override { return wants_stills; }
  void submit(const perception::DepthRequest& request) override {
    requests.push_back(request);
    perception::DepthResult r;
    r.request_id = request.id;
    r.uav = request.uav;
    r.T_W_C = request.reference.T_W_C_estimate;
    if (fail) {
      r.status = perception::DepthStatus::kNoDepth;
      r.detail = "no texture";
    } else {
      r.status = perception::DepthStatus::kOk;
      r.depth = DepthImage(width_, height_, 1, 2.0f);
      r.valid_fraction = 1.0;
    }
    done_.push_back(r);
  }
  std::vector<perception::DepthResult> takeResults() override { return std::exchange(done_, {}); }

  std::vector<perception::DepthRequest> requests;
  bool fail = false;
  bool wants_stills = false;

 private:
  int width_, height_;
  std::vector<perception::DepthResult> done_;
};

}  // namespace parallax::test
