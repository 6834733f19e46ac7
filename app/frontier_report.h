#pragma once
// Files that show the frontier structure: frontiers.json with every pair's score factors, and a
// top-down overview picture of the map with frontiers and their best pairs.

#include <filesystem>

#include "core/exploration/exploration_map.h"

namespace parallax::app {

void writeFrontiersJson(const exploration::ExplorationMap& world, const std::filesystem::path& path);
/// Top-down view: occupied columns coloured by height, free grey, unknown dark; frontier cells
/// coloured per cluster (dormant ones dim); each active frontier's best pair as two viewpoints
/// with their headings, joined by a segment coloured by the score (red 0, green >= 0.15), and
/// a thin line from the pair's midpoint to the frontier's mean.
void writeOverviewPng(const exploration::ExplorationMap& world, const std::filesystem::path& path,
                      double pixels_per_metre = 40.0);

}  // namespace parallax::app
