#pragma once
// Module-private: the grey image OpenCV's flow and tracking work on, from core's RgbImage
// (wrapped without a copy, converted once).

#include <opencv2/imgproc.hpp>

#include "core/common/image.h"

namespace parallax::perception {

inline cv::Mat greyImage(const RgbImage& rgb) {
  const cv::Mat view(rgb.height(), rgb.width(), CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat grey;
  cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

/// |∇I| in grey levels per pixel after a 5 × 5 Gaussian blur (CV_32F): where the image has
/// texture that flow and matching can follow, and where it is smooth (the sky).
inline cv::Mat blurredGradientMagnitude(const cv::Mat& grey) {
  cv::Mat blurred, gx, gy, magnitude;
  cv::GaussianBlur(grey, blurred, cv::Size(5, 5), 0.0);
  cv::Sobel(blurred, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);  // / 8: the Sobel kernel's weight
  cv::Sobel(blurred, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, magnitude);
  return magnitude;
}

}  // namespace parallax::perception
