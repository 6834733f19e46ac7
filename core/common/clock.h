#pragma once
// Clock interface with a simulated lockstep clock and a (scalable) wall clock.
//
// Thread contract: both clocks are thread-safe: one thread advances or reads, others wait.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stop_token>

#include "core/common/time.h"

namespace parallax {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimePoint now() const = 0;
  /// Blocks until now() >= t. Returns false if `stop` was requested first.
  virtual bool waitUntil(TimePoint t, std::stop_token stop) = 0;
};

/// Time moves only when advance() is called: the lockstep executor and every test use it.
class SimClock final : public Clock {
 public:
  explicit SimClock(TimePoint start = TimePoint{}) : now_(start) {}
  TimePoint now() const override;
  bool waitUntil(TimePoint t, std::stop_token stop) override;
  void advance(Duration d);
  void advanceTo(TimePoint t);

 private:
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  TimePoint now_;  // guarded by mutex_
};

/// Steady wall time since construction, multiplied by a speed factor (x1, x2, x5, x10 in the
/// GUI). Changing the speed keeps time continuous.
class WallClock final : public Clock {
 public:
  explicit WallClock(double speed = 1.0);
  TimePoint now() const override;
  bool waitUntil(TimePoint t, std::stop_token stop) override;
  void setSpeed(double speed);
  double speed() const;

 private:
  using Steady = std::chrono::steady_clock;
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  Steady::time_point anchor_wall_;  // guarded by mutex_
  TimePoint anchor_mission_;        // guarded by mutex_
  double speed_;                    // guarded by mutex_
  TimePoint nowLocked() const;
};

}  // namespace parallax
