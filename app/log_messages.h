#pragma once
// Reading the messages of a mission's log (core/record/mission_log.h wrote them): topics, stamps,
// poses and point clouds from their JSON. Each throws on a message that does not hold what its
// schema says (nlohmann::json's errors or InputError); the caller names the message.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/common/pose.h"
#include "core/geometry/camera_model.h"
#include "core/perception/depth_estimator.h"
#include "core/recording/mcap_reader.h"

namespace parallax::app {

/// A message's log time in seconds (the mission's clock).
double logTimeOf(const recording::McapMessage& message);

/// A view's still from the log (/uavN/pair/still).
struct LoggedStill {
  double t_s = 0.0;
  std::string jpeg;
};

/// A request and, once answered, its depth (/uavN/pair/request, /pair/depth, /pair/points).
struct LoggedPair {
  int uav = 0;
  std::uint64_t request_id = 0;
  std::uint64_t reference_sequence = 0, other_sequence = 0;
  double t_s = 0.0;
  Pose T_W_C_reference = Pose::Identity(), T_W_C_other = Pose::Identity();
  geometry::CameraIntrinsics camera;
  perception::PairKind kind = perception::PairKind::kViewpointPair;  // logs before 2026-12-22 have none: a viewpoint pair
  int frontier_id = -1;
  bool answered = false;
  std::string status;  // DepthStatus's name
  double valid_fraction = 0.0;
  std::vector<Vec3> points_C;  // the depth's decimated surface, reference optical frame
};

struct LoggedPairs {
  std::map<std::pair<int, std::uint64_t>, LoggedStill> stills;  // (uav, frame sequence) -> still
  std::vector<LoggedPair> pairs;                                // in the log's order
};

/// A parallax.DepthRequest message of drone `uav` (not yet answered); InputError for a camera
/// without a size or focal length.
LoggedPair depthRequestOf(const nlohmann::json& message, int uav, double t_s);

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
