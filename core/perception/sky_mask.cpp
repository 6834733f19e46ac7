#include "core/perception/sky_mask.h"

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "core/perception/grey_image.h"

namespace parallax::perception {

void SkyMaskParams::visit(ParamVisitor& v) {
  v.value("enabled", enabled);
  v.value("min_elevation_deg", min_elevation_deg, ParamRange::between(-90.0, 90.0));
  v.value("max_gradient", max_gradient, ParamRange::positive());
  v.value("min_brightness", min_brightness, ParamRange::between(0.0, 1.0));
  v.value("min_blue_excess", min_blue_excess, ParamRange::between(-1.0, 1.0));
  v.value("min_region_px", min_region_px, ParamRange::nonNegative());
}

void SkyMaskParams::validate() const {}

GrayImage skyMask(const RgbImage& rgb, const geometry::CameraIntrinsics& k, const Mat3& R_W_C, const SkyMaskParams& p) {
  GrayImage out(rgb.width(), rgb.height(), 1, 0);
  if (!p.enabled || rgb.empty()) return out;
  PARALLAX_CHECK(rgb.width() == k.width && rgb.height() == k.height);
  const cv::Mat gradient = blurredGradientMagnitude(greyImage(rgb));
  const geometry::PinholeCamera cam(k);
  const double sin_min = std::sin(p.min_elevation_deg * std::numbers::pi / 180.0);
  cv::Mat candidate(rgb.height(), rgb.width(), CV_8U, cv::Scalar(0));
  for (int v = 0; v < rgb.height(); ++v) {
    const std::uint8_t* px = rgb.row(v);
    for (int u = 0; u < rgb.width(); ++u, px += 3) {
      const Vec3 ray = R_W_C * cam.rayThrough(u, v);
      if (ray.z() < sin_min * ray.norm()) continue;
      if (gradient.at<float>(v, u) > p.max_gradient) continue;
      const double r = px[0] / 255.0, gr = px[1] / 255.0, b = px[2] / 255.0;
      if ((r + gr + b) / 3.0 < p.min_brightness || b - r < p.min_blue_excess) continue;
      candidate.at<std::uint8_t>(v, u) = 1;
    }
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(candidate, labels, stats, centroids, 4, CV_32S);
  std::vector<bool> sky(static_cast<std::size_t>(n), false);
  for (int l = 1; l < n; ++l) {
    sky[static_cast<std::size_t>(l)] =
        stats.at<int>(l, cv::CC_STAT_TOP) == 0 && stats.at<int>(l, cv::CC_STAT_AREA) >= p.min_region_px;
  }
  for (int v = 0; v < rgb.height(); ++v) {
    for (int u = 0; u < rgb.width(); ++u) {
      if (sky[static_cast<std::size_t>(labels.at<int>(v, u))]) out.at(u, v) = 255;
    }
  }
  return out;
}

}  // namespace parallax::perception
