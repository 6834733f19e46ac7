#pragma once
// The depth one drone asks for and gets back: each pair sent with the odometry's latest poses
// of its two views, the FlownPair record of each request, and each answer written into the
// drone's map as it comes (MapWriter: moved by the loop closures since the request).
//
// Thread contract: thread-compatible; the mission thread owns it.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "core/exploration/map_writer.h"
#include "core/mission/flown_pair.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class DepthRequests {
 public:
  /// `depth_for_both_views`: a pair asks for the depth of each of its views (as MASt3R's two
  /// pointmaps); false: of the first only.
  DepthRequests(UavId uav, const perception::Odometry& odometry, perception::DepthEstimator& depth, exploration::MapWriter& writer,
                bool depth_for_both_views);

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

 private:
  perception::PairView withLatestPose(const perception::PairView& view) const;

  UavId uav_;
  const perception::Odometry& odometry_;
  perception::DepthEstimator& depth_;
  exploration::MapWriter& writer_;
  bool both_views_;
  std::uint64_t next_request_ = 1;
  std::map<std::uint64_t, std::size_t> flown_index_;  // requests in flight -> their record in `flown`
};

}  // namespace parallax::mission
