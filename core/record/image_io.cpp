#include "core/record/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/common/errors.h"

namespace parallax::record {
namespace {
void write(const std::filesystem::path& path, const cv::Mat& m) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), m);
  } catch (const cv::Exception& e) {
    throw FileError(path.string() + ": " + e.what());
  }
  if (!ok) throw FileError(path.string() + ": cannot write image");
}
}  // namespace

void writeRgbPng(const RgbImage& rgb, const std::filesystem::path& path) {
  const cv::Mat view(rgb.height(), rgb.width(), CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  write(path, bgr);
}

void writeDepthPngMillimetres(const DepthImage& depth, const std::filesystem::path& path) {
  cv::Mat mm(depth.height(), depth.width(), CV_16UC1);
  for (int y = 0; y < depth.height(); ++y) {
    for (int x = 0; x < depth.width(); ++x) {
      const float d = depth.at(x, y);
      mm.at<std::uint16_t>(y, x) =
          (d > 0.0f && std::isfinite(d)) ? static_cast<std::uint16_t>(std::min(65535.0f, std::round(d * 1000.0f))) : 0;
    }
  }
  write(path, mm);
}

void writeDepthFloat(const DepthImage& depth, const std::filesystem::path& path) {
  const cv::Mat view(depth.height(), depth.width(), CV_32FC1, const_cast<float*>(depth.data()));
  write(path, view);
}

DepthImage readDepthFloat(const std::filesystem::path& path) {
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (m.empty() || m.type() != CV_32FC1) throw FileError(path.string() + ": not a float depth image");
  DepthImage depth(m.cols, m.rows, 1);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) depth.at(x, y) = m.at<float>(y, x);
  }
  return depth;
}

std::string encodeJpeg(const RgbImage& rgb, int quality) {
  const cv::Mat view(rgb.height(), rgb.width(), CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality})) throw std::runtime_error("JPEG encoding failed");
  return {bytes.begin(), bytes.end()};
}

RgbImage decodeRgb(std::string_view bytes) {
  const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(encoded, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return {};
  }
  if (bgr.empty()) return {};
  RgbImage rgb(bgr.cols, bgr.rows, 3);
  cv::Mat view(bgr.rows, bgr.cols, CV_8UC3, rgb.data());
  cv::cvtColor(bgr, view, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace parallax::record
