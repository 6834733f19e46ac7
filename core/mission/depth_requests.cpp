#include "core/mission/depth_requests.h"

#include <algorithm>
#include <utility>

namespace parallax::mission {

namespace {
// Stills kept after their requests went: a periodic pair's second view is the next one's first.
constexpr std::size_t kKeptStills = 4;
}  // namespace

DepthRequests::DepthRequests(VehicleLink& link, const perception::Odometry& odometry, perception::DepthEstimator& depth,
                             exploration::MapWriter& writer, const DepthRequestsParams& params)
    : link_(link), odometry_(odometry), depth_(depth), writer_(writer), params_(params) {}

perception::PairView DepthRequests::withLatestPose(const perception::PairView& view) const {
  // The odometry may have refined the frame's pose since the capture (a window solve, a
  // correction of its frame): both views are asked now, so that their relative pose is the
  // odometry's own and not split by a correction between the two captures.
  perception::PairView out = view;
  if (const auto pose = odometry_.cameraPoseOfFrame(view.frame.sequence)) out.T_W_C_estimate = *pose;
  return out;
}

const CameraFrame* DepthRequests::keptStill(std::uint64_t frame) const {
  const auto it = std::find_if(stills_.begin(), stills_.end(), [frame](const CameraFrame& s) { return s.sequence == frame; });
  return it == stills_.end() ? nullptr : &*it;
}

bool DepthRequests::needsStill(const perception::PairView& view) const {
  if (!depth_.wantsStills()) return false;
  const auto& rgb = view.frame.rgb;
  return !(rgb && rgb->width() == params_.still_width && rgb->height() == params_.still_height);
}

void DepthRequests::askForStill(const perception::PairView& view) {
  const std::uint64_t frame = view.frame.sequence;
  if (!needsStill(view) || keptStill(frame) || asked_.contains(frame)) return;
  // Asked before the request waits on it, so that a link that answers at once (the
  // simulator) has answered by the time sendReady() looks.
  asked_.insert(frame);
  link_.requestStill(frame);
}

bool DepthRequests::attachStill(perception::PairView& view) const {
  if (!needsStill(view)) return true;
  const CameraFrame* still = keptStill(view.frame.sequence);
  if (!still) return false;
  view.frame.rgb = still->rgb;  // null: the still cannot be had, and the estimator says so
  return true;
}

void DepthRequests::queue(TimePoint now, const perception::DepthRequest& request) {
  askForStill(request.reference);
  askForStill(request.other);
  waiting_.push_back({request, now});
}

void DepthRequests::submit(const perception::DepthRequest& request) {
  writer_.expect(request.id, odometry_.loopClosures(), request.reference.frame.stamp);
  depth_.submit(request);
}

void DepthRequests::sendReady(TimePoint now) {
  std::vector<CameraFrame> arrived;
  link_.takeStills(arrived);
  for (CameraFrame& still : arrived) {
    if (!asked_.erase(still.sequence)) continue;  // answered twice, or after we gave up on it
    if (!keptStill(still.sequence)) stills_.push_back(std::move(still));
  }
  while (!waiting_.empty()) {
    Waiting& w = waiting_.front();
    const bool complete = attachStill(w.request.reference) & attachStill(w.request.other);
    if (!complete) {
      if (now - w.since < fromSeconds(params_.still_timeout_s)) {
        // A still pushed out of the cache while the request waited behind another is asked again.
        askForStill(w.request.reference);
        askForStill(w.request.other);
        break;
      }
      // Gave up: the views without stills go without an image.
      for (perception::PairView* view : {&w.request.reference, &w.request.other}) {
        if (!attachStill(*view)) {
          asked_.erase(view->frame.sequence);
          view->frame.rgb = nullptr;
        }
      }
    }
    submit(w.request);
    waiting_.pop_front();
  }
  // Only the latest few stay (a waiting request whose still went is asked for it again).
  while (stills_.size() > kKeptStills) stills_.pop_front();
}

void DepthRequests::send(TimePoint now, const perception::PairView& reference, const perception::PairView& other,
                         perception::PairKind kind, int frontier_id, const exploration::ViewpointPair* planned,
                         std::vector<std::shared_ptr<const FlownPair>>& flown) {
  perception::DepthRequest r;
  r.id = next_request_++;
  r.uav = link_.uavId();
  r.reference = withLatestPose(reference);
  r.other = withLatestPose(other);
  r.kind = kind;
  r.frontier_id = frontier_id;
  queue(now, r);
  flown_index_[r.id] = flown.size();
  flown.push_back(std::make_shared<const FlownPair>(FlownPair::sent(r, planned, toSeconds(now))));
  if (params_.depth_for_both_views && reference.frame.sequence != other.frame.sequence) {
    r.id = next_request_++;
    std::swap(r.reference, r.other);
    queue(now, r);
  }
  sendReady(now);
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
