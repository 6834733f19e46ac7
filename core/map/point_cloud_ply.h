#pragma once
// ASCII PLY point clouds, coloured by height, for inspecting maps in MeshLab or CloudCompare.

#include <filesystem>
#include <span>
#include <string_view>

#include "core/common/pose.h"

namespace parallax::map {

/// Writes `points` as an ASCII PLY with a blue (z_low) to red (z_high) height ramp and
/// `comment` in the header. Throws FileError when the file cannot be written.
void writePointCloudPly(const std::filesystem::path& path, std::span<const Vec3> points, std::string_view comment,
                        double z_low, double z_high);

}  // namespace parallax::map
