#pragma once
// The pose source of the mission: the drone's body state estimated from what the link
// delivers (telemetry and camera frames). Implementations: the oracle (drivers/sim: ground
// truth with optional noise) and visual-inertial odometry (perception issue). The planner,
// controller and map use only this estimate.
//
// Thread contract: called from the mission's thread only.

#include <cstdint>
#include <optional>
#include <span>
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

/// A correction of the estimator's past: a place seen long ago was recognised, and the drift
/// since is taken out. Estimates up to `from` stay, estimates from `to` on move by `shift_W`,
/// and those in between by a share that grows linearly in time. That is what a
/// translation-only pose graph with one loop gives when the odometry's error grows as a random
/// walk (its variance in proportion to time): the loop's error spreads over the edges in
/// proportion to their variances. Yaw is not corrected (the compass holds it).
struct LoopClosure {
  TimePoint from;
  TimePoint to;
  Vec3 shift_W = Vec3::Zero();
  int inliers = 0;  // the recognised landmarks that agreed on it

  /// How far an estimate of time `t`, made before the closure, moves.
  Vec3 correctionAt(TimePoint t) const {
    if (t >= to) return shift_W;
    if (t <= from) return Vec3::Zero();
    return shift_W * (toSeconds(t - from) / toSeconds(to - from));
  }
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
  /// Every loop closure so far, oldest first. After one, latest() and cameraPoseOfFrame() are in
  /// the corrected frame; what a caller kept from before (a map's inputs) is corrected with
  /// LoopClosure::correctionAt. Empty for estimators without loop closure.
  virtual std::span<const LoopClosure> loopClosures() const { return {}; }
};

}  // namespace parallax::perception
