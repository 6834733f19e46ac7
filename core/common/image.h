#pragma once
// A minimal owning image: row-major, interleaved channels. core/ stays free of OpenCV so the
// simulator and the link layer can be used without it; perception wraps these buffers in
// cv::Mat headers without copying.

#include <cstdint>
#include <vector>

#include "core/common/check.h"

namespace parallax {

template <class T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels, T fill = T{})
      : width_(width), height_(height), channels_(channels),
        data_(static_cast<std::size_t>(width) * height * channels, fill) {
    PARALLAX_CHECK(width >= 0 && height >= 0 && channels > 0);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return data_.empty(); }

  T& at(int x, int y, int c = 0) { return data_[index(x, y, c)]; }
  const T& at(int x, int y, int c = 0) const { return data_[index(x, y, c)]; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T* row(int y) { return data_.data() + static_cast<std::size_t>(y) * width_ * channels_; }
  const T* row(int y) const {
    return data_.data() + static_cast<std::size_t>(y) * width_ * channels_;
  }
  std::size_t size() const { return data_.size(); }
  bool operator==(const Image&) const = default;

 private:
  std::size_t index(int x, int y, int c) const {
    return (static_cast<std::size_t>(y) * width_ + x) * channels_ + c;
  }
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
  std::vector<T> data_;
};

using RgbImage = Image<std::uint8_t>;  // 3 channels, R G B
using GrayImage = Image<std::uint8_t>;  // 1 channel
using DepthImage = Image<float>;  // metres along the optical axis; 0 = no surface

}  // namespace parallax
