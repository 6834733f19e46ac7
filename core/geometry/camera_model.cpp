#include "core/geometry/camera_model.h"

#include <cmath>
#include <numbers>

namespace parallax::geometry {

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

void CameraParams::visit(ParamVisitor& v) {
  v.value("width_px", width_px, ParamRange::between(16, 8192));
  v.value("height_px", height_px, ParamRange::between(16, 8192));
  v.value("diagonal_fov_deg", diagonal_fov_deg, ParamRange::between(10.0, 170.0));
  v.value("gimbal_pitch_down_deg", gimbal_pitch_down_deg, ParamRange::between(-30.0, 90.0));
}

void CameraParams::validate() const {}

CameraIntrinsics CameraIntrinsics::scaled(double scale) const {
  return CameraIntrinsics{.width = static_cast<int>(std::lround(width * scale)),
                          .height = static_cast<int>(std::lround(height * scale)),
                          .fx = fx * scale,
                          .fy = fy * scale,
                          .cx = (cx + 0.5) * scale - 0.5,
                          .cy = (cy + 0.5) * scale - 0.5};
}

CameraIntrinsics CameraParams::intrinsics() const {
  // Square pixels: the focal length follows from the half diagonal in pixels.
  const double half_diag_px = 0.5 * std::hypot(double(width_px), double(height_px));
  const double f = half_diag_px / std::tan(0.5 * diagonal_fov_deg * std::numbers::pi / 180.0);
  return CameraIntrinsics{.width = width_px,
                          .height = height_px,
                          .fx = f,
                          .fy = f,
                          .cx = 0.5 * (width_px - 1),
                          .cy = 0.5 * (height_px - 1)};
}

PinholeCamera::PinholeCamera(const CameraIntrinsics& intrinsics) : k_(intrinsics) {}

std::optional<Vec2> PinholeCamera::project(const Vec3& p_C) const {
  if (p_C.z() <= 1e-9) return std::nullopt;
  return Vec2(k_.fx * p_C.x() / p_C.z() + k_.cx, k_.fy * p_C.y() / p_C.z() + k_.cy);
}

Vec3 PinholeCamera::rayThrough(double u, double v) const {
  return Vec3((u - k_.cx) / k_.fx, (v - k_.cy) / k_.fy, 1.0);
}

bool PinholeCamera::inImage(const Vec2& px, double margin_px) const {
  // Pixel centres run from 0 to width-1; the image covers [-0.5, width-0.5).
  return px.x() >= -0.5 + margin_px && px.x() < k_.width - 0.5 - margin_px &&
         px.y() >= -0.5 + margin_px && px.y() < k_.height - 0.5 - margin_px;
}

bool PinholeCamera::sees(const Vec3& p_C, double min_depth_m, double max_depth_m) const {
  if (p_C.z() < min_depth_m || p_C.z() > max_depth_m) return false;
  const auto px = project(p_C);
  return px && inImage(*px);
}

double PinholeCamera::horizontalFov() const { return 2.0 * std::atan(0.5 * k_.width / k_.fx); }
double PinholeCamera::verticalFov() const { return 2.0 * std::atan(0.5 * k_.height / k_.fy); }

}  // namespace parallax::geometry
