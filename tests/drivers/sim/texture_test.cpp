// The procedural texture: the four-lane evaluation must be the scalar definition bit for bit
// (every rendered image, and so every simulated flight, depends on it).

#include "drivers/sim/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace parallax::sim {
namespace {

// The definition, one octave and one corner at a time (texture.h).
std::uint32_t referenceHash(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^ static_cast<std::uint32_t>(y) * 0xd8163841u ^
                    static_cast<std::uint32_t>(z) * 0xcb1ab31fu ^ seed;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  return h;
}

float referenceLattice(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  return static_cast<float>(referenceHash(x, y, z, seed) >> 8) * (1.0f / 16777216.0f);
}

float referenceSmooth(float t) { return t * t * (3.0f - 2.0f * t); }

float referenceValueNoise(float x, float y, float z, std::uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy), iz = static_cast<std::int32_t>(fz);
  const float tx = referenceSmooth(x - fx), ty = referenceSmooth(y - fy), tz = referenceSmooth(z - fz);
  const float c000 = referenceLattice(ix, iy, iz, seed), c100 = referenceLattice(ix + 1, iy, iz, seed);
  const float c010 = referenceLattice(ix, iy + 1, iz, seed), c110 = referenceLattice(ix + 1, iy + 1, iz, seed);
  const float c001 = referenceLattice(ix, iy, iz + 1, seed), c101 = referenceLattice(ix + 1, iy, iz + 1, seed);
  const float c011 = referenceLattice(ix, iy + 1, iz + 1, seed), c111 = referenceLattice(ix + 1, iy + 1, iz + 1, seed);
  const float x00 = c000 + tx * (c100 - c000), x10 = c010 + tx * (c110 - c010);
  const float x01 = c001 + tx * (c101 - c001), x11 = c011 + tx * (c111 - c011);
  const float y0 = x00 + ty * (x10 - x00), y1 = x01 + ty * (x11 - x01);
  return y0 + tz * (y1 - y0);
}

float referenceFractal(const Eigen::Vector3f& p, float base_frequency, int octaves, float gain, std::uint32_t seed) {
  float sum = 0.0f, norm = 0.0f, amplitude = 1.0f, f = base_frequency;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * referenceValueNoise(p.x() * f + 17.1f * o, p.y() * f + 31.7f * o, p.z() * f + 5.3f * o,
                                           seed + 101u * static_cast<std::uint32_t>(o));
    norm += amplitude;
    amplitude *= gain;
    f *= 2.03f;
  }
  return sum / norm;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

TEST(FractalNoise, MatchesTheScalarDefinitionBitForBit) {
  std::mt19937 rng(7);
  // Scene coordinates on both sides of zero and on lattice points, where floor matters most.
  std::uniform_real_distribution<float> coordinate(-60.0f, 60.0f);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3f p(coordinate(rng), coordinate(rng), coordinate(rng));
    if (i % 10 == 0) p = p.array().round();            // integer coordinates
    if (i % 10 == 1) p.x() = -0.0f;                    // a signed zero
    const std::uint32_t seed = rng();
    for (int octaves = 1; octaves <= kMaxFractalOctaves; ++octaves) {
      const float expected = referenceFractal(p, 2.5f, octaves, 0.75f, seed);
      const float actual = fractalNoise(p, 2.5f, octaves, 0.75f, seed);
      ASSERT_TRUE(sameBits(expected, actual)) << "p = " << p.transpose() << ", octaves " << octaves << ": "
                                              << expected << " against " << actual;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 20000 * kMaxFractalOctaves);
}

TEST(FractalNoise, StaysInTheUnitInterval) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coordinate(-20.0f, 20.0f);
  float lo = 1.0f, hi = 0.0f;
  for (int i = 0; i < 20000; ++i) {
    const float n = fractalNoise({coordinate(rng), coordinate(rng), coordinate(rng)}, 2.5f, 5, 0.75f, 11u);
    lo = std::min(lo, n);
    hi = std::max(hi, n);
  }
  EXPECT_GE(lo, 0.0f);
  EXPECT_LT(hi, 1.0f);
  EXPECT_LT(lo, 0.3f);  // and it uses the range: a texture, not a constant
  EXPECT_GT(hi, 0.7f);
}

TEST(SurfaceAlbedo, RichIsTheDefinitionsFineNoiseAndCoarseTint) {
  const SurfaceMaterial material{TextureKind::kRich, {0.5f, 0.6f, 0.7f}, 1234u};
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> coordinate(-30.0f, 30.0f);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3f p(coordinate(rng), coordinate(rng), coordinate(rng));
    const float fine = referenceFractal(p, 2.5f, 5, 0.75f, material.seed);
    const float coarse = referenceFractal(p, 0.35f, 1, 0.5f, material.seed ^ 0x9e37u);
    const float n = std::clamp(0.5f + 2.2f * (fine - 0.5f), 0.0f, 1.0f);
    const Eigen::Vector3f expected = (material.color * (0.25f + 1.1f * n) * (0.8f + 0.4f * coarse)).cwiseMin(1.0f);
    const Eigen::Vector3f actual = surfaceAlbedo(material, p);
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(sameBits(expected[c], actual[c])) << "p = " << p.transpose();
  }
}

}  // namespace
}  // namespace parallax::sim
