#pragma once
// Deterministic randomness. Every consumer derives its own stream from the mission seed and a
// stream name, so adding a consumer never shifts the numbers another one draws.

#include <cstdint>
#include <random>
#include <string_view>

namespace parallax {

/// SplitMix64 finaliser: a good 64-bit mix for hashing seeds and coordinates.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t hashName(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::string_view stream,
                                   std::uint64_t index = 0) {
  return mix64(mix64(seed ^ hashName(stream)) + index);
}

/// Uniform double in [0, 1) from a hash: for per-pixel noise that must not depend on the
/// order in which threads visit pixels.
constexpr double hashToUnit(std::uint64_t h) {
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

using Rng = std::mt19937_64;

/// Standard normal sample from two hashes (Box–Muller), order-independent.
double hashToGaussian(std::uint64_t h);

/// Cheap approximately normal sample (Irwin–Hall: four 16-bit uniforms of one hash, scaled to
/// unit variance; support +-3.46). For image noise, where millions are drawn per second.
inline float hashToApproxGaussian(std::uint64_t h) {
  h = mix64(h);
  const float sum = float(h & 0xffff) + float((h >> 16) & 0xffff) + float((h >> 32) & 0xffff) +
                    float(h >> 48);
  return (sum * (1.0f / 65536.0f) - 2.0f) * 1.7320508f;
}

}  // namespace parallax
