#include "drivers/sim/texture.h"

#include <algorithm>
#include <array>
#include <cstdint>

#include "core/common/check.h"

namespace parallax::sim {
namespace {

// Four lanes of lattice noise at once (GCC/Clang vector extensions: SSE2 on x86-64, NEON on
// ARM). Each lane does exactly the float and integer operations of the scalar definition, so
// the texture, and every image rendered with it, is the same bit for bit; only the speed
// changes (the texture is most of a rendered pixel's cost).
using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
using Uint4 = std::uint32_t __attribute__((vector_size(16)));

// Per-axis hash constants of the lattice: a corner (x, y, z) hashes x·A ^ y·B ^ z·C ^ seed.
constexpr std::uint32_t kHashX = 0x8da6b343u, kHashY = 0xd8163841u, kHashZ = 0xcb1ab31fu;
constexpr std::uint32_t kHashMix = 0x2c1b3c6du;

// One multiply-xorshift round: enough decorrelation for a texture, and cheap (this runs
// 48 times per rendered pixel).
inline Uint4 finishHash(Uint4 h) {
  h ^= h >> 15;
  h *= kHashMix;
  h ^= h >> 12;
  return h;
}

// The lattice value of a hashed corner, in [0, 1): its top 24 bits (exact in a float).
inline Float4 latticeValue(Uint4 h) {
  return __builtin_convertvector(reinterpret_cast<Int4>(h >> 8), Float4) * (1.0f / 16777216.0f);
}

// floor(v) as float and as integer. Truncation rounds towards zero; a truncated value above v
// (negative non-integers) is one too high. Exact for |v| < 2^31, the range the lattice index
// needs anyway.
inline void floor4(Float4 v, Float4* floor_f, Int4* floor_i) {
  Int4 i = __builtin_convertvector(v, Int4);
  i += reinterpret_cast<Int4>(__builtin_convertvector(i, Float4) > v);  // the mask is −1 where true
  *floor_i = i;
  *floor_f = __builtin_convertvector(i, Float4);
}

inline Float4 smooth(Float4 t) { return t * t * (3.0f - 2.0f * t); }

// Trilinearly interpolated lattice noise in [0, 1], four samples at once.
Float4 valueNoise4(Float4 x, Float4 y, Float4 z, Uint4 seed) {
  Float4 fx, fy, fz;
  Int4 ix, iy, iz;
  floor4(x, &fx, &ix);
  floor4(y, &fy, &iy);
  floor4(z, &fz, &iz);
  // The products of a cell's far corners follow from the near ones: (i + 1)·A = i·A + A in
  // wrapping unsigned arithmetic.
  const Uint4 x0 = reinterpret_cast<Uint4>(ix) * kHashX, x1 = x0 + kHashX;
  const Uint4 y0 = reinterpret_cast<Uint4>(iy) * kHashY, y1 = y0 + kHashY;
  const Uint4 z0 = reinterpret_cast<Uint4>(iz) * kHashZ, z1 = z0 + kHashZ;
  const Float4 c000 = latticeValue(finishHash(x0 ^ y0 ^ z0 ^ seed));
  const Float4 c100 = latticeValue(finishHash(x1 ^ y0 ^ z0 ^ seed));
  const Float4 c010 = latticeValue(finishHash(x0 ^ y1 ^ z0 ^ seed));
  const Float4 c110 = latticeValue(finishHash(x1 ^ y1 ^ z0 ^ seed));
  const Float4 c001 = latticeValue(finishHash(x0 ^ y0 ^ z1 ^ seed));
  const Float4 c101 = latticeValue(finishHash(x1 ^ y0 ^ z1 ^ seed));
  const Float4 c011 = latticeValue(finishHash(x0 ^ y1 ^ z1 ^ seed));
  const Float4 c111 = latticeValue(finishHash(x1 ^ y1 ^ z1 ^ seed));
  const Float4 tx = smooth(x - fx), ty = smooth(y - fy), tz = smooth(z - fz);
  const Float4 x00 = c000 + tx * (c100 - c000), x10 = c010 + tx * (c110 - c010);
  const Float4 x01 = c001 + tx * (c101 - c001), x11 = c011 + tx * (c111 - c011);
  const Float4 y0i = x00 + ty * (x10 - x00), y1i = x01 + ty * (x11 - x01);
  return y0i + tz * (y1i - y0i);
}

// One octave of fractal noise to evaluate: its lattice coordinates and seed, and its weight.
struct Octave {
  float x, y, z;
  std::uint32_t seed;
  float amplitude;
};

// Writes the octaves of fractalNoise(p, base_frequency, octaves, gain, seed) to out[0, octaves).
void appendOctaves(const Eigen::Vector3f& p, float base_frequency, int octaves, float gain,
                   std::uint32_t seed, Octave* out) {
  float amplitude = 1.0f, f = base_frequency;
  for (int o = 0; o < octaves; ++o) {
    // Offsets per octave keep lattice points of different octaves from lining up.
    out[o] = Octave{p.x() * f + 17.1f * o, p.y() * f + 31.7f * o, p.z() * f + 5.3f * o,
                    seed + 101u * static_cast<std::uint32_t>(o), amplitude};
    amplitude *= gain;
    f *= 2.03f;  // not exactly 2: avoids visible periodic alignment
  }
}

// The noise values of `count` octaves, four at a time (unused lanes repeat the last octave).
void evaluateOctaves(const Octave* octaves, int count, float* values) {
  for (int first = 0; first < count; first += 4) {
    Float4 x, y, z;
    Uint4 seed;
    for (int lane = 0; lane < 4; ++lane) {
      const Octave& o = octaves[std::min(first + lane, count - 1)];
      x[lane] = o.x;
      y[lane] = o.y;
      z[lane] = o.z;
      seed[lane] = o.seed;
    }
    const Float4 v = valueNoise4(x, y, z, seed);
    for (int lane = 0; lane < 4 && first + lane < count; ++lane) values[first + lane] = v[lane];
  }
}

// Σ a_o·v_o / Σ a_o over octaves [first, first + count), summed in octave order.
float weightedSum(const Octave* octaves, const float* values, int first, int count) {
  float sum = 0.0f, norm = 0.0f;
  for (int o = first; o < first + count; ++o) {
    sum += octaves[o].amplitude * values[o];
    norm += octaves[o].amplitude;
  }
  return sum / norm;
}

}  // namespace

float fractalNoise(const Eigen::Vector3f& p, float base_frequency, int octaves, float gain,
                   std::uint32_t seed) {
  PARALLAX_CHECK(octaves >= 1 && octaves <= kMaxFractalOctaves);
  std::array<Octave, kMaxFractalOctaves> batch;
  std::array<float, kMaxFractalOctaves> values;
  appendOctaves(p, base_frequency, octaves, gain, seed, batch.data());
  evaluateOctaves(batch.data(), octaves, values.data());
  return weightedSum(batch.data(), values.data(), 0, octaves);
}

Eigen::Vector3f surfaceAlbedo(const SurfaceMaterial& m, const Eigen::Vector3f& p) {
  if (m.texture == TextureKind::kWeak) {
    const float n = fractalNoise(p, 0.5f, 2, 0.5f, m.seed);
    return m.color * (0.875f + 0.25f * (n - 0.5f));
  }
  // Fractal noise stretched around its mean so the full contrast range is used, plus a coarse
  // tint that makes large surfaces distinguishable. Both in one batch: two passes of four lanes.
  constexpr int kFine = 5, kCoarse = 1;
  std::array<Octave, kFine + kCoarse> batch;
  std::array<float, kFine + kCoarse> values;
  appendOctaves(p, 2.5f, kFine, 0.75f, m.seed, batch.data());
  appendOctaves(p, 0.35f, kCoarse, 0.5f, m.seed ^ 0x9e37u, batch.data() + kFine);
  evaluateOctaves(batch.data(), kFine + kCoarse, values.data());
  const float fine = weightedSum(batch.data(), values.data(), 0, kFine);
  const float coarse = weightedSum(batch.data(), values.data(), kFine, kCoarse);
  const float n = std::clamp(0.5f + 2.2f * (fine - 0.5f), 0.0f, 1.0f);
  return (m.color * (0.25f + 1.1f * n) * (0.8f + 0.4f * coarse)).cwiseMin(1.0f);
}

}  // namespace parallax::sim
