#pragma once
// Viewpoints and viewpoint pairs: the unit the planner visits instead of FUEL's single
// viewpoint, so that the two images taken there can be triangulated.

#include <array>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/pose.h"

namespace parallax::exploration {

struct Viewpoint {
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;
  std::vector<std::uint16_t> visible;  // indices into the frontier's downsampled cells (sorted)
};

/// Every factor of the paper's reconstructability heuristic, kept so that the GUI and the
/// logs can show why a pair was chosen.
struct PairScore {
  double alpha_rad = 0.0;   // parallax: angle at the frontier between the two viewpoints
  double d_m = 0.0;         // larger of the two viewpoint-frontier distances
  double theta1_rad = 0.0;  // observation angles to the frontier normal
  double theta2_rad = 0.0;
  double w1 = 0.0, w2 = 0.0, w3 = 0.0, w4 = 0.0;
  double overlap = 0.0;     // |C1 n C2| / |C1 u C2|
  double h = 0.0;           // the score used for ranking (depends on the evaluation mode)
};

enum class SamplingMode : std::uint8_t { kUniform, kLine, kCombined };
enum class PairEvaluation : std::uint8_t { kHeuristic, kOverlap, kNone };

inline constexpr std::array<std::pair<std::string_view, SamplingMode>, 3> kSamplingModeNames{
    {{"uniform", SamplingMode::kUniform}, {"line", SamplingMode::kLine}, {"combined", SamplingMode::kCombined}}};
inline constexpr std::array<std::pair<std::string_view, PairEvaluation>, 3> kPairEvaluationNames{
    {{"heuristic", PairEvaluation::kHeuristic}, {"overlap", PairEvaluation::kOverlap}, {"none", PairEvaluation::kNone}}};

struct ViewpointPair {
  Viewpoint first;
  Viewpoint second;  // equal to first in `none` mode (single viewpoints)
  PairScore score;
  SamplingMode sampled_by = SamplingMode::kUniform;  // kUniform or kLine
  bool single = false;
  Vec3 midpoint() const { return 0.5 * (first.position + second.position); }
};

}  // namespace parallax::exploration
