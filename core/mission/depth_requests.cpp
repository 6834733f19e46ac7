#include "core/mission/depth_requests.h"

#include <utility>

namespace parallax::mission {

DepthRequests::DepthRequests(UavId uav, const perception::Odometry& odometry, perception::DepthEstimator& depth,
                             exploration::MapWriter& writer, bool depth_for_both_views)
    : uav_(uav), odometry_(odometry), depth_(depth), writer_(writer), both_views_(depth_for_both_views) {}

perception::PairView DepthRequests::withLatestPose(const perception::PairView& view) const {
  // The odometry may have refined the frame's pose since the capture (a window solve, a
  // correction of its frame): both views are asked now, so that their relative pose is the
  // odometry's own and not split by a correction between the two captures.
  perception::PairView out = view;
  if (const auto pose = odometry_.cameraPoseOfFrame(view.frame.sequence)) out.T_W_C_estimate = *pose;
  return out;
}

void DepthRequests::send(TimePoint now, const perception::PairView& reference, const perception::PairView& other,
                         perception::PairKind kind, int frontier_id, const exploration::ViewpointPair* planned,
                         std::vector<std::shared_ptr<const FlownPair>>& flown) {
  perception::DepthRequest r;
  r.id = next_request_++;
  r.uav = uav_;
  r.reference = withLatestPose(reference);
  r.other = withLatestPose(other);
  r.kind = kind;
  r.frontier_id = frontier_id;
  auto submit = [&] {
    writer_.expect(r.id, odometry_.loopClosures(), r.reference.frame.stamp);
    depth_.submit(r);
  };
  submit();
  flown_index_[r.id] = flown.size();
  flown.push_back(std::make_shared<const FlownPair>(FlownPair::sent(r, planned, toSeconds(now))));
  if (both_views_ && reference.frame.sequence != other.frame.sequence) {
    r.id = next_request_++;
    std::swap(r.reference, r.other);
    submit();
  }
}

void DepthRequests::takeAnswers(const OnAnswer& on_answer, std::vector<std::shared_ptr<const FlownPair>>& flown) {
  for (const perception::DepthResult& r : depth_.takeResults()) {
    std::optional<exploration::MapWriter::DepthWrite> written;
    if (r.ok()) {
      written = writer_.writeDepth(r, odometry_.loopClosures());
    } else {
      writer_.forget(r.request_id);
    }
    on_answer(r, written ? &*written : nullptr);
    const auto it = flown_index_.find(r.request_id);
    if (it == flown_index_.end()) continue;  // the second view's depth of depth_for_both_views
    std::shared_ptr<const FlownPair>& record = flown[it->second];
    // Published states are never modified: the answered pair is a new one.
    record = std::make_shared<const FlownPair>(record->answered(r, written ? &written->timing : nullptr));
    flown_index_.erase(it);
  }
}

}  // namespace parallax::mission
