#pragma once
// How a fleet's merged log names each line's source.

#include <cstddef>
#include <string>

namespace parallax::mission {

/// Log lines start with a fixed-width "[    t.tt s] " stamp (ExplorationAgent, BaseNode).
inline constexpr std::size_t kLogStampChars = 13;

/// A drone's (uav >= 0) or the base node's (uav < 0) log line as a fleet's merged log shows it:
/// "[    t.tt s] uav 2: text" (the line's own stamp, then its source).
std::string fleetLogLine(const std::string& line, int uav);

}  // namespace parallax::mission
