#pragma once
// The visual-inertial odometry's state (visual_inertial_odometry.h): the camera's 4-DoF pose
// on its stabilised gimbal, the window's keyframes and the landmarks they see. Shared by the
// estimator and its place recognition (place_recognition.h).

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <unordered_map>

#include "core/common/pose.h"
#include "core/common/time.h"
#include "core/perception/feature_tracker.h"

namespace parallax::perception {

/// The camera's 4-DoF pose: p_W and yaw ψ (the gimbal holds roll and pitch).
struct VioState {
  double x[4] = {0, 0, 0, 0};
  Vec3 position() const { return Vec3(x[0], x[1], x[2]); }
};

struct VioKeyframe {
  std::uint64_t sequence = 0;
  TimePoint stamp;
  VioState state;
  std::map<std::uint64_t, Eigen::Vector2d> observations;  // track id -> pixel
};
using VioWindow = std::deque<VioKeyframe>;  // oldest first

struct VioLandmark {
  double X[3] = {0, 0, 0};
  // Refined by a window solve with at least `mature_observations` views: when those views
  // leave the window while the track lives on, the landmark stays as a fixed point (its
  // position carries what the dropped keyframes knew, which a re-triangulation from the
  // window's shorter baselines would lose).
  bool mature = false;
  // Recognised again after leaving the window: fixed in the solves from then on (it carries
  // the pose of the time it was mapped, which is what removes the drift since).
  bool anchored = false;
  std::optional<Descriptor> descriptor;  // its appearance in the last keyframe that saw it
  Vec3 seen_from = Vec3::Zero();         // that keyframe's camera centre
  Vec3 first_seen_from = Vec3::Zero();   // the camera centre of the first keyframe that saw it
  TimePoint dormant_since{};             // when it left the window (dormant landmarks)
};
using VioLandmarks = std::unordered_map<std::uint64_t, VioLandmark>;  // by track id

/// The camera on the stabilised gimbal: its orientation is the body's yaw and the fixed pitch.
struct GimbalCamera {
  Mat3 R_C_Y = Mat3::Identity();  // camera from the yaw frame: the gimbal pitch and the optical axes
  Pose pose(const VioState& s) const {
    Pose T = Pose::Identity();
    T.linear() = rotationFromYaw(s.x[3]) * R_C_Y.transpose();
    T.translation() = s.position();
    return T;
  }
};

}  // namespace parallax::perception
