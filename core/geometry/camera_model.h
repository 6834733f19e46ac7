#pragma once
// Pinhole camera of a DJI Mini 3 Pro class drone and its field-of-view tests.
// Pixel (u, v) = (0, 0) is the centre of the top-left pixel (OpenCV convention).

#include <Eigen/Core>
#include <optional>

#include "core/common/params.h"
#include "core/common/pose.h"

namespace parallax::geometry {

using Vec2 = Eigen::Vector2d;

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  Eigen::Matrix3d K() const;
  /// The same camera at `scale` times the resolution (pixel centres at integer coordinates).
  CameraIntrinsics scaled(double scale) const;
};

struct CameraParams {
  int width_px = 640;
  int height_px = 480;
  // DJI Mini 3 Pro: 82.1 deg diagonal field of view at 4:3 (about 69.7 x 55.1 deg).
  double diagonal_fov_deg = 82.1;
  // Gimbal pitch below the horizon; the gimbal compensates body roll and pitch.
  double gimbal_pitch_down_deg = 0.0;

  void visit(ParamVisitor& v);
  void validate() const;
  CameraIntrinsics intrinsics() const;
};

class PinholeCamera {
 public:
  explicit PinholeCamera(const CameraIntrinsics& intrinsics);
  const CameraIntrinsics& intrinsics() const { return k_; }

  /// Pixel of a point in the optical frame; nullopt behind the camera.
  std::optional<Vec2> project(const Vec3& p_C) const;
  /// Ray through a pixel, in the optical frame, with z = 1 (so its length scales z-depth).
  Vec3 rayThrough(double u, double v) const;
  /// Point at z-depth `depth` through pixel (u, v).
  Vec3 backProject(double u, double v, double depth) const { return rayThrough(u, v) * depth; }
  bool inImage(const Vec2& px, double margin_px = 0.0) const;
  /// True when p_C projects inside the image and lies within [min, max] z-depth.
  bool sees(const Vec3& p_C, double min_depth_m, double max_depth_m) const;

  double horizontalFov() const;  // radians, full angle
  double verticalFov() const;

 private:
  CameraIntrinsics k_;
};

}  // namespace parallax::geometry
