#pragma once
// Reading the messages of a mission's log (app/mission_log.h wrote them): topics, stamps,
// poses and point clouds from their JSON. Each throws on a message that does not hold what its
// schema says (nlohmann::json's errors or InputError); the caller names the message.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/pose.h"

namespace parallax::app {

/// A drone's (uav >= 0) or the base node's (uav < 0) log line as a fleet's merged log shows it:
/// "[    t.tt s] uav 2: text" (the line's own stamp, then its source).
std::string fleetLogLine(const std::string& line, int uav);

/// "/uav2/pose/truth" -> 2 and `rest` "pose/truth"; -1 for other topics.
int droneOfTopic(const std::string& topic, std::string* rest);
/// A foxglove Time ({sec, nsec}) in seconds.
double secondsOf(const nlohmann::json& stamp);
/// A foxglove Pose ({position, orientation}).
Pose poseOf(const nlohmann::json& pose);
/// The decoded base64 `data` of a message.
std::string bytesOf(const nlohmann::json& message);

/// A foxglove.PointCloud's points in the world (its pose applied), and a uint32 field and a
/// uint8 field when asked for by name (absent fields give zeros).
struct CloudPoints {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> ids;
  std::vector<std::uint8_t> flags;
};
CloudPoints pointsOf(const nlohmann::json& cloud, const char* id_field = nullptr, const char* flag_field = nullptr);

}  // namespace parallax::app
