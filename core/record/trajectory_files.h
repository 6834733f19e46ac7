#pragma once
// Trajectory and telemetry files others can open: TUM for evo, CSV with a fixed header.

#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "core/common/messages.h"
#include "core/eval/metrics.h"
#include "core/mission/exploration_agent.h"

namespace parallax::record {

/// TUM format: "t x y z qx qy qz qw" per line, seconds and metres, world frame (z up), of
/// estimated poses.
void writeEstimateTum(std::span<const eval::StampedPose> poses, const std::filesystem::path& path);
/// The same format, the header's comment naming the poses ("ground truth body pose").
void writePoseTum(std::span<const eval::StampedPose> poses, const std::filesystem::path& path, std::string_view what);
/// One row per planning step: where a slow step's time went and what it tried (docs/metrics.md).
void writePlanningSteps(const std::vector<mission::PlanningStep>& steps, const std::filesystem::path& path);
/// Fixed header with units; one row per telemetry sample.
void writeTelemetryCsv(const std::vector<Telemetry>& samples, const std::filesystem::path& path);

}  // namespace parallax::record
