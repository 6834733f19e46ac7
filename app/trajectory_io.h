#pragma once
// The simulator's ground truth as a TUM file (core/record/trajectory_files.h writes the rest).

#include <filesystem>
#include <vector>

#include "drivers/sim/sim_world.h"

namespace parallax::app {

/// TUM format, the header naming the poses "ground truth body pose".
void writeGroundTruthTum(const std::vector<sim::GroundTruthSample>& samples, const std::filesystem::path& path);

}  // namespace parallax::app
