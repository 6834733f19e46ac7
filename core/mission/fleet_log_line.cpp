#include "core/mission/fleet_log_line.h"

#include <algorithm>

namespace parallax::mission {

std::string fleetLogLine(const std::string& line, int uav) {
  const std::string source = uav < 0 ? "base node: " : "uav " + std::to_string(uav) + ": ";
  return line.substr(0, kLogStampChars) + source + line.substr(std::min(kLogStampChars, line.size()));
}

}  // namespace parallax::mission
