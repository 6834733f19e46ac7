#pragma once
// Trajectory and telemetry files others can open: TUM for evo, CSV with a fixed header.

#include <filesystem>
#include <span>
#include <vector>

#include "core/common/messages.h"
#include "core/eval/metrics.h"
#include "drivers/sim/sim_world.h"

namespace parallax::app {

/// TUM format: "t x y z qx qy qz qw" per line, seconds and metres, world frame (z up).
void writeGroundTruthTum(const std::vector<sim::GroundTruthSample>& samples,
                         const std::filesystem::path& path);
/// The same format for estimated poses.
void writeEstimateTum(std::span<const eval::StampedPose> poses, const std::filesystem::path& path);
/// Fixed header with units; one row per telemetry sample.
void writeTelemetryCsv(const std::vector<Telemetry>& samples, const std::filesystem::path& path);

}  // namespace parallax::app
