#include "drivers/sim/texture.h"

#include <cmath>

namespace parallax::sim {
namespace {

inline std::uint32_t hash3(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(y) * 0xd8163841u ^
                    static_cast<std::uint32_t>(z) * 0xcb1ab31fu ^ seed;
  // One multiply-xorshift round: enough decorrelation for a texture, and cheap (this runs
  // 48 times per rendered pixel).
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  return h;
}

inline float lattice(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  return static_cast<float>(hash3(x, y, z, seed) >> 8) * (1.0f / 16777216.0f);
}

inline float smooth(float t) { return t * t * (3.0f - 2.0f * t); }

// Trilinearly interpolated lattice noise in [0, 1].
float valueNoise(float x, float y, float z, std::uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy),
             iz = static_cast<std::int32_t>(fz);
  const float tx = smooth(x - fx), ty = smooth(y - fy), tz = smooth(z - fz);
  const float c000 = lattice(ix, iy, iz, seed), c100 = lattice(ix + 1, iy, iz, seed);
  const float c010 = lattice(ix, iy + 1, iz, seed), c110 = lattice(ix + 1, iy + 1, iz, seed);
  const float c001 = lattice(ix, iy, iz + 1, seed), c101 = lattice(ix + 1, iy, iz + 1, seed);
  const float c011 = lattice(ix, iy + 1, iz + 1, seed), c111 = lattice(ix + 1, iy + 1, iz + 1, seed);
  const float x00 = c000 + tx * (c100 - c000), x10 = c010 + tx * (c110 - c010);
  const float x01 = c001 + tx * (c101 - c001), x11 = c011 + tx * (c111 - c011);
  const float y0 = x00 + ty * (x10 - x00), y1 = x01 + ty * (x11 - x01);
  return y0 + tz * (y1 - y0);
}

}  // namespace

float fractalNoise(const Eigen::Vector3f& p, float base_frequency, int octaves, float gain,
                   std::uint32_t seed) {
  float sum = 0.0f, norm = 0.0f, amplitude = 1.0f, f = base_frequency;
  for (int o = 0; o < octaves; ++o) {
    // Offsets per octave keep lattice points of different octaves from lining up.
    sum += amplitude * valueNoise(p.x() * f + 17.1f * o, p.y() * f + 31.7f * o, p.z() * f + 5.3f * o,
                                  seed + 101u * static_cast<std::uint32_t>(o));
    norm += amplitude;
    amplitude *= gain;
    f *= 2.03f;  // not exactly 2: avoids visible periodic alignment
  }
  return sum / norm;
}

Eigen::Vector3f surfaceAlbedo(const SurfaceMaterial& m, const Eigen::Vector3f& p) {
  if (m.texture == TextureKind::kWeak) {
    const float n = fractalNoise(p, 0.5f, 2, 0.5f, m.seed);
    return m.color * (0.875f + 0.25f * (n - 0.5f));
  }
  // Fractal noise stretched around its mean so the full contrast range is used, plus a coarse
  // tint that makes large surfaces distinguishable.
  const float fine = fractalNoise(p, 2.5f, 5, 0.75f, m.seed);
  const float coarse = fractalNoise(p, 0.35f, 1, 0.5f, m.seed ^ 0x9e37u);
  const float n = std::clamp(0.5f + 2.2f * (fine - 0.5f), 0.0f, 1.0f);
  return (m.color * (0.25f + 1.1f * n) * (0.8f + 0.4f * coarse)).cwiseMin(1.0f);
}

}  // namespace parallax::sim
