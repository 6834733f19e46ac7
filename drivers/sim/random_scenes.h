#pragma once
// Seeded random scenes: the sweep set that no parameter is tuned on (`parallax make-scenes
// --random SEED --kind indoor|outdoor --out DIR`).
//
// - indoor: a hall under a low ceiling (2.6-3.3 m), split by one or two inner walls with
//   1.0-1.2 m doorways, rows of shelves, beams at head height, columns and crates;
// - outdoor: a yard under open sky with a fence, low walls with 1.0-1.2 m gates, pillars,
//   pipes on supports, vehicles, crates, and patches of weakly textured ground;
// - both: obstacles from 0.3 m up to the ceiling, every obstacle at least `kMinGapM` from the
//   others and from the walls (so the doorways and gates are the narrowest passages), nothing
//   in front of a doorway or gate, and the drones' starts in free space.
//
// The same kind and seed give the same files on every machine (the draws use the raw 64-bit
// stream, not the standard library's distributions).

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "drivers/sim/scene_writer.h"

namespace parallax::sim {

enum class RandomSceneKind : std::uint8_t { kIndoor, kOutdoor };
inline constexpr std::array<std::pair<std::string_view, RandomSceneKind>, 2> kRandomSceneKindNames{
    {{"indoor", RandomSceneKind::kIndoor}, {"outdoor", RandomSceneKind::kOutdoor}}};

/// The narrowest clear gap the generator leaves between obstacles (a doorway is narrower).
inline constexpr double kMinGapM = 1.3;

/// A doorway or a gate: an opening in a wall the drone must fly through.
struct Passage {
  Vec3 centre = Vec3::Zero();  // on the ground, in the middle of the opening
  double width_m = 0.0;
  double height_m = 0.0;       // clear height (a gate in a low wall: the wall's height)
  bool wall_along_x = false;   // the wall runs along x (the passage is crossed along y)
};

struct RandomScene {
  std::string name;  // "<kind>-<seed>"
  SceneFiles files;
  std::vector<Passage> passages;
};

RandomScene makeRandomScene(RandomSceneKind kind, std::uint64_t seed);

/// Writes the scene into `<dir>/<name>/` and returns that folder. Throws FileError.
std::filesystem::path writeRandomScene(RandomSceneKind kind, std::uint64_t seed, const std::filesystem::path& dir);

}  // namespace parallax::sim
