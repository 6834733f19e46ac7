#pragma once
// The depth one drone asks for and gets back: each pair sent with the odometry's latest poses
// of its two views, the FlownPair record of each request, and each answer written into the
// drone's map as it comes (MapWriter: moved by the loop closures since the request).
//
// An estimator that wants stills (DepthEstimator::wantsStills) gets each view's
// full-resolution still from the drone's link: a pair waits until both are in (the
// simulator's come at once, a relay's later), then goes to the estimator; requests go in the
// order they were sent. A still that does not come within `still_timeout_s`, or cannot be
// had, leaves its view without an image, which the estimator answers as kNoImage.
//
// Thread contract: thread-compatible; the mission thread owns it.

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "core/common/vehicle_link.h"
#include "core/exploration/map_writer.h"
#include "core/mission/flown_pair.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

struct DepthRequestsParams {
  bool depth_for_both_views = false;  // a pair asks for the depth of each view (as MASt3R's two pointmaps)
  int still_width = 0, still_height = 0;  // [px] the camera's full resolution: a stream frame this size is a still
  double still_timeout_s = 5.0;       // a view waits this long for its still
};

class DepthRequests {
 public:
  DepthRequests(VehicleLink& link, const perception::Odometry& odometry, perception::DepthEstimator& depth,
                exploration::MapWriter& writer, const DepthRequestsParams& params);

  /// Sends the pair `reference`/`other` of `kind` (at `frontier_id`, planned as `planned`, for
  /// the pairs planned at a frontier); its record is appended to `flown`.
  void send(TimePoint now, const perception::PairView& reference, const perception::PairView& other, perception::PairKind kind,
            int frontier_id, const exploration::ViewpointPair* planned, std::vector<std::shared_ptr<const FlownPair>>& flown);

  /// The answer to one request: `written` is its write into the map (nullptr: a failure, which
  /// wrote nothing).
  using OnAnswer = std::function<void(const perception::DepthResult&, const exploration::MapWriter::DepthWrite* written)>;
  /// Every answer since the last call, in order: an ok one written into the map first, then
  /// `on_answer`, then its record in `flown` updated.
  void takeAnswers(const OnAnswer& on_answer, std::vector<std::shared_ptr<const FlownPair>>& flown);
  /// Takes the stills that came and sends the requests they complete (or that waited too long).
  void sendReady(TimePoint now);
  /// Requests waiting for their stills.
  std::size_t waitingForStills() const { return waiting_.size(); }

 private:
  struct Waiting {
    perception::DepthRequest request;
    TimePoint since;
  };
  perception::PairView withLatestPose(const perception::PairView& view) const;
  bool needsStill(const perception::PairView& view) const;
  /// Asks the link for the view's still unless it is here or asked for already.
  void askForStill(const perception::PairView& view);
  /// Puts the view's still on it; false while it has not come.
  bool attachStill(perception::PairView& view) const;
  /// The still of `frame` among those kept (nullptr: none).
  const CameraFrame* keptStill(std::uint64_t frame) const;
  void queue(TimePoint now, const perception::DepthRequest& request);
  void submit(const perception::DepthRequest& request);

  VehicleLink& link_;
  const perception::Odometry& odometry_;
  perception::DepthEstimator& depth_;
  exploration::MapWriter& writer_;
  DepthRequestsParams params_;
  std::uint64_t next_request_ = 1;
  std::map<std::uint64_t, std::size_t> flown_index_;  // requests in flight -> their record in `flown`
  std::deque<Waiting> waiting_;                        // in the order sent
  std::deque<CameraFrame> stills_;                     // the latest stills come, oldest first (no image: cannot be had)
  std::set<std::uint64_t> asked_;                      // frames asked for, not answered yet
};

}  // namespace parallax::mission
