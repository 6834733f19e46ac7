#pragma once
// The pose source of the mission: the drone's body state estimated from what the link
// delivers (telemetry and camera frames). Implementations: the oracle (drivers/sim: ground
// truth with optional noise) and visual-inertial odometry (perception issue). The planner,
// controller and map use only this estimate.
//
// Thread contract: called from the mission's thread only.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "core/common/messages.h"
#include "core/common/pose.h"

namespace parallax::perception {

enum class OdometryQuality : std::uint8_t { kGood, kDegraded, kLost };

constexpr const char* qualityName(OdometryQuality q) {
  switch (q) {
    case OdometryQuality::kGood: return "good";
    case OdometryQuality::kDegraded: return "degraded";
    case OdometryQuality::kLost: return "lost";
  }
  return "?";
}

struct OdometryEstimate {
  TimePoint stamp;
  Vec3 position_W = Vec3::Zero();
  Vec3 velocity_W = Vec3::Zero();
  double yaw_rad = 0.0;
  OdometryQuality quality = OdometryQuality::kGood;
};

/// The 3-D points an estimate rests on at one keyframe (a VIO's landmarks seen from it), in
/// the estimate's world frame: what registering the estimate to a map needs.
struct TrackedStructure {
  std::uint64_t keyframe_sequence = 0;  // the frame the points were seen from
  TimePoint stamp;
  Vec3 camera_centre_W = Vec3::Zero();
  std::vector<Vec3> points_W;
};

class Odometry {
 public:
  virtual ~Odometry() = default;
  virtual std::string_view name() const = 0;
  virtual void addTelemetry(const Telemetry& telemetry) = 0;
  virtual void addFrame(const CameraFrame& frame) = 0;
  /// The latest body-state estimate, none before initialisation.
  virtual std::optional<OdometryEstimate> latest() const = 0;
  /// The estimate carried forward to `now` (the readings arrive at 10 Hz, up to 100 ms old: at
  /// 1 rad/s the last one is up to 6 deg behind). Estimators that are current already return latest().
  virtual std::optional<OdometryEstimate> predicted(TimePoint /*now*/) const { return latest(); }
  /// The estimated camera pose of a frame already added, none if unknown or too old.
  virtual std::optional<Pose> cameraPoseOfFrame(std::uint64_t sequence) const = 0;
  /// The structure of the latest keyframe; none for estimators that keep none (the oracle).
  virtual std::optional<TrackedStructure> trackedStructure() const { return std::nullopt; }
};

}  // namespace parallax::perception
