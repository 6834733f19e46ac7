#pragma once
// Image files written by the app (OpenCV codecs). Each throws FileError on failure.

#include <filesystem>
#include <string>
#include <string_view>

#include "core/common/image.h"

namespace parallax::record {

void writeRgbPng(const RgbImage& rgb, const std::filesystem::path& path);
/// 16-bit PNG in millimetres; 0 = no surface (values above 65.535 m saturate).
void writeDepthPngMillimetres(const DepthImage& depth, const std::filesystem::path& path);
/// 32-bit float TIFF in metres.
void writeDepthFloat(const DepthImage& depth, const std::filesystem::path& path);
DepthImage readDepthFloat(const std::filesystem::path& path);

/// A JPEG of `rgb` (quality 1..100), for the mission's log. Throws std::runtime_error if
/// OpenCV cannot encode it.
std::string encodeJpeg(const RgbImage& rgb, int quality);
/// An RGB image from JPEG (or PNG) bytes; empty when the bytes are not an image.
RgbImage decodeRgb(std::string_view bytes);

}  // namespace parallax::record
