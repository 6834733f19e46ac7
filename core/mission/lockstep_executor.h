#pragma once
// Runs components in a fixed order on a simulated clock: at each step every component that is
// due ticks in registration order, then the clock advances by one step. Planning takes no
// simulated time; its wall time is measured and reported. Deterministic by construction.
//
// Thread contract: thread-compatible; everything runs on the caller's thread.

#include <functional>
#include <vector>

#include "core/common/clock.h"
#include "core/common/component.h"

namespace parallax::mission {
using parallax::Component;
using parallax::ComponentTiming;

class LockstepExecutor {
 public:
  /// `step` is the base tick; every period must be a multiple of it.
  LockstepExecutor(SimClock& clock, Duration step);

  /// Components tick in the order they were added. The first tick is at the current time.
  void add(Component& component, Duration period);

  /// Ticks due components at the current time, then advances the clock by one step.
  void step();
  /// Steps until `done()` is true (checked before each step) or `limit` is reached.
  /// Returns true when `done()` ended the run.
  bool runUntil(const std::function<bool()>& done, TimePoint limit);
  void runFor(Duration d);

  TimePoint now() const { return clock_.now(); }
  Duration stepSize() const { return step_; }
  std::vector<ComponentTiming> timings() const;

 private:
  struct Entry {
    Component* component;
    std::int64_t period_steps;
    std::int64_t next_step;
    ComponentTiming timing;
  };
  SimClock& clock_;
  Duration step_;
  std::int64_t step_index_ = 0;
  std::vector<Entry> entries_;
};

}  // namespace parallax::mission
