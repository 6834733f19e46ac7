#include "core/mission/lockstep_executor.h"

#include <algorithm>
#include <chrono>

#include "core/common/check.h"

namespace parallax::mission {

LockstepExecutor::LockstepExecutor(SimClock& clock, Duration step) : clock_(clock), step_(step) {
  PARALLAX_CHECK(step.count() > 0);
}

void LockstepExecutor::add(Component& component, Duration period) {
  PARALLAX_CHECK(period.count() > 0 && period.count() % step_.count() == 0);
  entries_.push_back(Entry{&component, period.count() / step_.count(), step_index_,
                           ComponentTiming{component.name()}});
}

void LockstepExecutor::step() {
  const TimePoint now = clock_.now();
  for (Entry& e : entries_) {
    if (e.next_step > step_index_) continue;
    const auto start = std::chrono::steady_clock::now();
    e.component->tick(now);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    e.timing.ticks++;
    e.timing.total_wall_s += wall;
    e.timing.max_wall_s = std::max(e.timing.max_wall_s, wall);
    e.next_step += e.period_steps;
  }
  ++step_index_;
  clock_.advance(step_);
}

bool LockstepExecutor::runUntil(const std::function<bool()>& done, TimePoint limit) {
  while (clock_.now() < limit) {
    if (done()) return true;
    step();
  }
  return done();
}

void LockstepExecutor::runFor(Duration d) {
  const TimePoint limit = clock_.now() + d;
  while (clock_.now() < limit) step();
}

std::vector<ComponentTiming> LockstepExecutor::timings() const {
  std::vector<ComponentTiming> out;
  for (const Entry& e : entries_) out.push_back(e.timing);
  return out;
}

}  // namespace parallax::mission
