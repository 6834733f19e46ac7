#pragma once
// Frames and poses.
//
// World frame W: right-handed, z up (ENU-like: x east, y north). Yaw is the rotation about +z,
// counter-clockwise from +x, in radians. Body frame B: x forward, y left, z up (FLU).
// Camera (optical) frame C: z along the viewing direction, x right, y down (OpenCV).
//
// Naming: T_W_B is the pose of B in W (maps points from B to W); p_W is a point in W.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace parallax {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Pose = Eigen::Isometry3d;

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

/// Signed smallest rotation from angle a to angle b.
inline double angleDiff(double b, double a) { return wrapAngle(b - a); }

inline Mat3 rotationFromYaw(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).matrix(); }

/// Body pose from position and yaw (roll and pitch zero).
inline Pose poseFromXyzYaw(const Vec3& p, double yaw) {
  Pose T = Pose::Identity();
  T.linear() = rotationFromYaw(yaw);
  T.translation() = p;
  return T;
}

/// Yaw of a rotation: the heading of its x axis projected on the ground plane.
inline double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// Rotation from roll, pitch, yaw (ZYX: yaw about z, then pitch about y, then roll about x).
inline Mat3 rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .matrix();
}

/// Body x, y, z of the camera optical frame: optical z = body x, optical x = -body y,
/// optical y = -body z (camera looking forward, gimbal pitch 0).
inline Mat3 rotationBodyFromOptical() {
  Mat3 R;
  R.col(0) = -Vec3::UnitY();
  R.col(1) = -Vec3::UnitZ();
  R.col(2) = Vec3::UnitX();
  return R;
}

/// Camera pose in the world for a stabilised gimbal: the camera follows the body's yaw only
/// (roll and pitch are compensated by the gimbal), tilted by gimbal_pitch (positive = down).
inline Pose cameraPoseFromBody(const Vec3& p_W_B, double yaw, double gimbal_pitch_down_rad) {
  Pose T = Pose::Identity();
  T.linear() = rotationFromYaw(yaw) *
               Eigen::AngleAxisd(gimbal_pitch_down_rad, Vec3::UnitY()).matrix() *
               rotationBodyFromOptical();
  T.translation() = p_W_B;
  return T;
}

}  // namespace parallax
