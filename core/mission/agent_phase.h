#pragma once
// Where a drone's mission is, named once for the log, the summary and the operator's view.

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

}  // namespace parallax::mission
