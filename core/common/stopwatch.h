#pragma once
// Wall-clock timing of algorithm stages for the timing reports (never for behaviour: runs must
// not depend on how fast the machine is).

#include <chrono>

namespace parallax {

using SteadyClock = std::chrono::steady_clock;

/// Milliseconds from `start` to now.
inline double msSince(SteadyClock::time_point start) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

/// Milliseconds from `a` to `b`.
inline double msBetween(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace parallax
