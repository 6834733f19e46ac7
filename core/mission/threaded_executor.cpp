#include "core/mission/threaded_executor.h"

#include <algorithm>
#include <chrono>

#include "core/common/check.h"

namespace parallax::mission {

ThreadedExecutor::ThreadedExecutor(Clock& clock) : clock_(clock) {}

ThreadedExecutor::~ThreadedExecutor() { stop(); }

void ThreadedExecutor::add(Component& component, Duration period, const std::string& thread_name) {
  PARALLAX_CHECK(!running());
  PARALLAX_CHECK(period.count() > 0);
  auto it = std::find_if(groups_.begin(), groups_.end(),
                         [&](const auto& g) { return g->name == thread_name; });
  if (it == groups_.end()) {
    groups_.push_back(std::make_unique<Group>(Group{thread_name, {}}));
    it = groups_.end() - 1;
  }
  (*it)->entries.push_back(Entry{&component, period, clock_.now(), ComponentTiming{component.name()}});
}

void ThreadedExecutor::start() {
  PARALLAX_CHECK(!running());
  for (auto& g : groups_) {
    Group* group = g.get();
    threads_.emplace_back([this, group](std::stop_token stop) { runGroup(*group, stop); });
  }
}

void ThreadedExecutor::stop() {
  for (auto& t : threads_) t.request_stop();
  threads_.clear();  // jthread joins
}

void ThreadedExecutor::runGroup(Group& group, std::stop_token stop) {
  while (!stop.stop_requested()) {
    TimePoint next = TimePoint::max();
    for (const Entry& e : group.entries) next = std::min(next, e.next);
    if (!clock_.waitUntil(next, stop)) return;
    const TimePoint now = clock_.now();
    for (Entry& e : group.entries) {
      if (e.next > now) continue;
      const auto start = std::chrono::steady_clock::now();
      e.component->tick(now);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      {
        std::lock_guard lock(timing_mutex_);
        e.timing.ticks++;
        e.timing.total_wall_s += wall;
        e.timing.max_wall_s = std::max(e.timing.max_wall_s, wall);
      }
      // Skip missed periods instead of bursting to catch up after a slow tick.
      do e.next += e.period; while (e.next <= now);
    }
  }
}

std::vector<ComponentTiming> ThreadedExecutor::timings() const {
  std::lock_guard lock(timing_mutex_);
  std::vector<ComponentTiming> out;
  for (const auto& g : groups_) {
    for (const Entry& e : g->entries) out.push_back(e.timing);
  }
  return out;
}

}  // namespace parallax::mission
