#pragma once
// A view a drone captures for a pair: the first camera frame stamped at or after the time the
// capture was asked for (the drone settled at a viewpoint), with the odometry's camera pose
// for it. A frame the odometry has no pose for yet leaves the capture waiting for the next.
//
// Thread contract: a value type; the agent owns it.

#include <optional>
#include <utility>

#include "core/common/time.h"
#include "core/perception/depth_estimator.h"

namespace parallax::mission {

class ViewCapture {
 public:
  /// Capture the first frame stamped at or after `from`.
  void captureFrom(TimePoint from) { after_ = from; }
  /// A capture was asked for and no frame answered it yet.
  bool waiting() const { return after_.has_value(); }
  /// A frame stamped `stamp` would complete the waiting capture.
  bool wants(TimePoint stamp) const { return after_ && stamp >= *after_; }
  /// The view of a frame it wants (nullopt: no pose for it; the capture waits for the next).
  void offer(const std::optional<perception::PairView>& view) {
    captured_ = view;
    if (captured_) after_.reset();
  }
  bool ready() const { return captured_.has_value(); }
  /// The captured view, handed out once (nullopt while there is none).
  std::optional<perception::PairView> take() { return std::exchange(captured_, std::nullopt); }

 private:
  std::optional<TimePoint> after_;
  std::optional<perception::PairView> captured_;
};

}  // namespace parallax::mission
