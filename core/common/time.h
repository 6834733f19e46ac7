#pragma once
// Mission time. Every component reads time from a Clock (see clock.h), never from the system:
// in lockstep runs the clock is simulated, so identical seeds give identical runs.

#include <chrono>
#include <cstdint>

namespace parallax {

using Duration = std::chrono::nanoseconds;

/// Tag for the mission time axis: zero is the start of the mission (or of the simulation).
struct MissionClockTag {};
using TimePoint = std::chrono::time_point<MissionClockTag, Duration>;

constexpr double toSeconds(Duration d) { return std::chrono::duration<double>(d).count(); }
constexpr double toSeconds(TimePoint t) { return toSeconds(t.time_since_epoch()); }

constexpr Duration fromSeconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}
constexpr TimePoint timeFromSeconds(double s) { return TimePoint(fromSeconds(s)); }

/// Period of a rate given in hertz.
constexpr Duration periodFromHz(double hz) { return fromSeconds(1.0 / hz); }

}  // namespace parallax
