#pragma once

#include <cstdint>

namespace parallax {

/// Index of a drone in the mission, 0-based and dense.
using UavId = int;

}  // namespace parallax
