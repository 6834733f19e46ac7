#pragma once
// One viewpoint pair flown at the target frontier (the paper's task): at the pair's first
// viewpoint capture a view, hop to its second viewpoint, capture again, and hand both views to
// the depth estimator (AgentMapping). A single-view "pair" is captured once. A hop no planner
// finds removes that pair from the frontier (its other pairs remain) and counts a failure; a
// frontier still there after max_pairs_per_frontier pairs is left alone (FrontierBookkeeping).
//
// Thread contract: thread-compatible; the agent owns it.

#include <optional>
#include <string>

#include "core/mission/agent_mapping.h"
#include "core/mission/agent_workspace.h"
#include "core/perception/odometry.h"

namespace parallax::mission {

class PairVisit {
 public:
  PairVisit(AgentWorkspace& workspace, AgentMapping& mapping);

  /// One step of the pair's task (AgentTask kToFirst once arrived and not replanned,
  /// kCaptureFirst, kToSecond, kCaptureSecond).
  void step(TimePoint now, const perception::OdometryEstimate& est);
  /// At the first viewpoint (or a narrow way's end, where a narrow pair starts): capture.
  void arrivedAtFirst(TimePoint now);
  /// The pair starts over (a pause, a link outage, a scan cancelled).
  void reset() { first_view_.reset(); }

 private:
  /// The way from the first viewpoint of the target to its second; narrow when only the narrow
  /// planner found one (a pair reached by a narrow way).
  struct Hop {
    planning::CheckedTrajectory way;
    bool narrow = false;
  };
  Hop planHop(TimePoint now, const perception::OdometryEstimate& est);
  void captureFirst(TimePoint now, const perception::OdometryEstimate& est);
  void follow(const Hop& hop);
  void failFrontier(int id, TimePoint now, const std::string& why);
  /// A pair (or single view) flown at the target: after max_pairs_per_frontier the frontier is
  /// left alone while it stays unchanged, and so is any frontier at that place.
  void countVisit(TimePoint now);

  AgentWorkspace& ws_;
  AgentMapping& mapping_;
  std::optional<perception::PairView> first_view_;
};

}  // namespace parallax::mission
