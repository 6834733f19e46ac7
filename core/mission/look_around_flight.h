#pragma once
// Flies LookAround scans (look_around.h): turns on the spot, the first view, the vertical hop,
// the second view, and back to the scan's height; each pair goes to the depth estimator
// through `submit`. A hop the planner refuses, or one the safety monitor stops, gives that
// heading up; the scan goes on with the next.
//
// Thread contract: thread-compatible; the agent owns it.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/mission/flight.h"
#include "core/mission/look_around.h"
#include "core/mission/view_capture.h"
#include "core/planning/exploration_planner.h"

namespace parallax::mission {

class LookAroundFlight {
 public:
  using Note = std::function<void(TimePoint, const std::string&)>;
  using Submit = std::function<void(TimePoint, const perception::PairView& first, const perception::PairView& second)>;
  LookAroundFlight(const LookAroundParams& params, const ArrivalTolerance& arrival, Note note, Submit submit);

  /// A scan from where `est` is, the drone hovering, unless one was flown at this place or it
  /// has no heading left (`skip_first`: the take-off pair's heading); false then.
  bool start(TimePoint now, const perception::OdometryEstimate& est, bool skip_first, double floor_z, std::string_view why,
             Flight& flight);
  bool active() const { return scan_.has_value(); }
  /// Ends the scan where it is (a pause, a link outage); its place stays scanned.
  void cancel();

  struct Step {
    bool done = false;          // the scan is over: plan from here
    bool stop_handled = false;  // the scan acted on the safety monitor's stop
  };
  /// One step; `stopped`: the safety monitor stopped the drone since the last step.
  Step step(TimePoint now, const perception::OdometryEstimate& est, bool stopped, Flight& flight, ViewCapture& capture,
            const planning::ExplorationPlanner& planner, const trajectory::PredictedPaths& neighbours);

  int scans() const { return scans_; }
  int pairs() const { return pairs_; }

 private:
  void advance(TimePoint now);

  LookAroundParams params_;
  ArrivalTolerance arrival_;
  Note note_;
  Submit submit_;
  std::optional<LookAround> scan_;
  std::optional<perception::PairView> first_;  // the current heading's first view
  std::vector<Vec3> scanned_places_;           // where scans were flown
  TimePoint step_since_{};                     // when the scan's current step began
  int scans_ = 0;
  int pairs_ = 0;
};

}  // namespace parallax::mission
