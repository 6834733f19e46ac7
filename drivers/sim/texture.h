#pragma once
// World-space procedural surface texture. Every view of a point sees the same albedo, so
// optical flow and stereo can match across viewpoints (brightness constancy under the
// view-independent Lambertian shading of the renderer).
//
// rich: fractal value noise, 5 octaves from 2.5 cycles/m (finest wavelength ~2.5 cm, >= 3 px at
//       4 m for the DJI camera), full contrast.
// weak: 2 octaves from 0.5 cycles/m at 25 % contrast: a homogeneous surface on which
//       classical matchers fail, as the paper's open area.

#include <Eigen/Core>
#include <cstdint>

#include "drivers/sim/scene.h"

namespace parallax::sim {

struct SurfaceMaterial {
  TextureKind texture = TextureKind::kRich;
  Eigen::Vector3f color{0.6f, 0.6f, 0.6f};
  std::uint32_t seed = 0;
};

/// Albedo in [0, 1] per channel at world point p.
Eigen::Vector3f surfaceAlbedo(const SurfaceMaterial& material, const Eigen::Vector3f& p_W);

inline constexpr int kMaxFractalOctaves = 8;

/// Fractal value noise in [0, 1]: `octaves` (1 to kMaxFractalOctaves) octaves from
/// `base_frequency` cycles per metre, each `gain` times the amplitude of the one before.
float fractalNoise(const Eigen::Vector3f& p, float base_frequency, int octaves, float gain,
                   std::uint32_t seed);

}  // namespace parallax::sim
