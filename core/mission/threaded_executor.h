#pragma once
// Runs the same components as the lockstep executor on worker threads against any Clock
// (the wall clock for the GUI and real drones). Components that share a thread name run on
// one thread in registration order; different threads exchange data only through mailboxes.
//
// Thread contract: add() before start(); start()/stop() from the owning thread.

#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/clock.h"
#include "core/common/component.h"

namespace parallax::mission {
using parallax::Component;
using parallax::ComponentTiming;

class ThreadedExecutor {
 public:
  explicit ThreadedExecutor(Clock& clock);
  ~ThreadedExecutor();
  ThreadedExecutor(const ThreadedExecutor&) = delete;
  ThreadedExecutor& operator=(const ThreadedExecutor&) = delete;

  void add(Component& component, Duration period, const std::string& thread_name);
  void start();
  /// Requests every thread to stop after its current tick and joins them.
  void stop();
  bool running() const { return !threads_.empty(); }
  std::vector<ComponentTiming> timings() const;

 private:
  struct Entry {
    Component* component;
    Duration period;
    TimePoint next;
    ComponentTiming timing;
  };
  struct Group {
    std::string name;
    std::vector<Entry> entries;
  };
  void runGroup(Group& group, std::stop_token stop);

  Clock& clock_;
  std::vector<std::unique_ptr<Group>> groups_;
  std::vector<std::jthread> threads_;
  mutable std::mutex timing_mutex_;  // guards Entry::timing while threads run
};

}  // namespace parallax::mission
