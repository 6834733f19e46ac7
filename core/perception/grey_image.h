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

}  // namespace parallax::perception
