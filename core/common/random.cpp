#include "core/common/random.h"

#include <cmath>
#include <numbers>

namespace parallax {

double hashToGaussian(std::uint64_t h) {
  const double u1 = 1.0 - hashToUnit(mix64(h));  // (0, 1]
  const double u2 = hashToUnit(mix64(h ^ 0x5bd1e995ULL));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace parallax
