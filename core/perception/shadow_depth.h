#pragma once
// A DepthEstimator that serves the flight from one estimator and passes every request, with
// other poses, to a second one: the shadow. The shadow's results go to a sink (a second map
// that is scored), never to the agent, so the flight does not depend on them. Depth variants,
// and the map an odometry variant would build, are compared on one identical flight instead
// of on missions that diverge at the first different depth image (`parallax run --depth
// shadow`). The twin of ShadowedOdometry.
//
// Thread contract: as DepthEstimator (the mission's thread). The sink runs on that thread,
// inside submit() or takeResults().

#include <functional>
#include <map>
#include <optional>

#include "core/perception/depth_estimator.h"

namespace parallax::perception {

class ShadowedDepth final : public DepthEstimator {
 public:
  /// The shadow's version of a flight request (other poses); nullopt skips it (e.g. a frame
  /// whose pose the shadow odometry no longer knows).
  using Rewrite = std::function<std::optional<DepthRequest>(const DepthRequest&)>;
  /// A shadow result with the request it answers.
  using Sink = std::function<void(const DepthResult&, const DepthRequest&)>;

  ShadowedDepth(DepthEstimator& primary, DepthEstimator& shadow, Rewrite rewrite, Sink sink)
      : primary_(primary), shadow_(shadow), rewrite_(std::move(rewrite)), sink_(std::move(sink)) {}

  std::string_view name() const override { return primary_.name(); }
  /// The shadow sees the flight's requests: their views carry what either wants.
  bool wantsStills() const override { return primary_.wantsStills() || shadow_.wantsStills(); }
  void submit(const DepthRequest& request) override {
    primary_.submit(request);
    if (auto shadowed = rewrite_(request)) {
      pending_.emplace(shadowed->id, *shadowed);
      shadow_.submit(*shadowed);
      drainShadow();
    }
  }
  std::vector<DepthResult> takeResults() override {
    drainShadow();
    return primary_.takeResults();
  }
  /// Requests the shadow has not answered yet.
  std::size_t pending() const { return pending_.size(); }

 private:
  void drainShadow() {
    for (const DepthResult& r : shadow_.takeResults()) {
      const auto it = pending_.find(r.request_id);
      if (it == pending_.end()) continue;  // not ours: cannot happen with a private shadow
      sink_(r, it->second);
      pending_.erase(it);
    }
  }

  DepthEstimator& primary_;
  DepthEstimator& shadow_;
  Rewrite rewrite_;
  Sink sink_;
  std::map<std::uint64_t, DepthRequest> pending_;
};

}  // namespace parallax::perception
