#pragma once
// Where a drone's mission is and what it does there, named once for the log, the summary and
// the operator's view.

#include <array>
#include <cstdint>
#include <string_view>
#include <utility>

#include "core/common/params.h"

namespace parallax::mission {

enum class AgentPhase : std::uint8_t { kWaitLink, kTakingOff, kExploring, kReturning, kLanding, kDone };
inline constexpr std::array<std::pair<std::string_view, AgentPhase>, 6> kAgentPhaseNames{{
    {"waiting for link", AgentPhase::kWaitLink},
    {"taking off", AgentPhase::kTakingOff},
    {"exploring", AgentPhase::kExploring},
    {"returning", AgentPhase::kReturning},
    {"landing", AgentPhase::kLanding},
    {"done", AgentPhase::kDone},
}};

inline std::string_view phaseName(AgentPhase p) { return enumName<AgentPhase>(p, kAgentPhaseNames); }

/// The task while exploring: a viewpoint pair's four steps, or one of the flights that get the
/// drone out of a place it cannot plan from.
enum class AgentTask : std::uint8_t {
  kNone,            // between tasks: the next plan is due
  kToFirst,         // to a pair's first viewpoint
  kCaptureFirst,
  kToSecond,        // the hop between the pair's viewpoints
  kCaptureSecond,
  kEscape,          // out of a start too close to the map (planning::EscapeParams)
  kLookAround,      // LookAround
  kApproach,        // to see a way again at close range (PoseErrorMargin)
  kPassage,         // a narrow way, slowly (NarrowPassageParams)
};
inline constexpr std::array<std::pair<std::string_view, AgentTask>, 9> kAgentTaskNames{{
    {"planning", AgentTask::kNone},
    {"to the first viewpoint", AgentTask::kToFirst},
    {"capturing the first view", AgentTask::kCaptureFirst},
    {"to the second viewpoint", AgentTask::kToSecond},
    {"capturing the second view", AgentTask::kCaptureSecond},
    {"backing away from the map to plan", AgentTask::kEscape},
    {"looking around: a vertical pair on every side", AgentTask::kLookAround},
    {"approaching a narrow way to see it again", AgentTask::kApproach},
    {"through a narrow way, slowly", AgentTask::kPassage},
}};

/// A drone's mission at a glance.
struct AgentStatus {
  AgentPhase phase = AgentPhase::kWaitLink;
  AgentTask task = AgentTask::kNone;
  bool paused = false;     // by the operator: hovering
  bool link_lost = false;  // the link reports kLost: nothing is planned or sent until it is back
  bool done() const { return phase == AgentPhase::kDone; }
};

/// What the drone does, in words for the operator.
inline std::string_view describeStatus(const AgentStatus& s) {
  if (s.link_lost) return "link lost: the drone brakes to a hover";
  if (s.paused) return "paused: hovering";
  if (s.task == AgentTask::kNone && s.phase != AgentPhase::kExploring) return phaseName(s.phase);
  return enumName<AgentTask>(s.task, kAgentTaskNames);
}

}  // namespace parallax::mission
