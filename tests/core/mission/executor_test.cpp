#include <gtest/gtest.h>

#include <semaphore>
#include <mutex>
#include <string>

#include "core/mission/lockstep_executor.h"
#include "core/mission/threaded_executor.h"

namespace parallax::mission {
namespace {

class Recorder final : public Component {
 public:
  Recorder(std::string name, std::vector<std::string>& log, std::mutex& m)
      : name_(std::move(name)), log_(log), mutex_(m) {}
  std::string_view name() const override { return name_; }
  void tick(TimePoint now) override {
    std::lock_guard lock(mutex_);
    log_.push_back(name_ + "@" + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count()));
    ++ticks;
  }
  int ticks = 0;

 private:
  std::string name_;
  std::vector<std::string>& log_;
  std::mutex& mutex_;
};

TEST(LockstepExecutorTest, TicksDueComponentsInRegistrationOrderAtTheirPeriods) {
  SimClock clock;
  LockstepExecutor ex(clock, std::chrono::milliseconds(10));
  std::vector<std::string> log;
  std::mutex m;
  Recorder sim("sim", log, m), ctrl("ctrl", log, m);
  ex.add(sim, std::chrono::milliseconds(10));
  ex.add(ctrl, std::chrono::milliseconds(50));
  ex.runFor(std::chrono::milliseconds(100));
  EXPECT_EQ(sim.ticks, 10);
  EXPECT_EQ(ctrl.ticks, 2);
  EXPECT_EQ(log[0], "sim@0");
  EXPECT_EQ(log[1], "ctrl@0");
  EXPECT_EQ(log[6], "sim@50");
  EXPECT_EQ(log[7], "ctrl@50");
  EXPECT_DOUBLE_EQ(toSeconds(clock.now()), 0.1);
  EXPECT_EQ(ex.timings()[1].ticks, 2u);
}

TEST(LockstepExecutorTest, RunUntilStopsWhenDone) {
  SimClock clock;
  LockstepExecutor ex(clock, std::chrono::milliseconds(10));
  std::vector<std::string> log;
  std::mutex m;
  Recorder r("r", log, m);
  ex.add(r, std::chrono::milliseconds(10));
  EXPECT_TRUE(ex.runUntil([&] { return r.ticks >= 5; }, timeFromSeconds(10)));
  EXPECT_EQ(r.ticks, 5);
  EXPECT_FALSE(ex.runUntil([] { return false; }, timeFromSeconds(0.2)));
}

// A component that signals every tick, so the test can step the clock tick by tick.
class Counter final : public Component {
 public:
  std::string_view name() const override { return "counter"; }
  void tick(TimePoint now) override {
    last = now;
    ++ticks;
    ticked.release();
  }
  std::atomic<int> ticks{0};
  std::atomic<TimePoint> last{};
  std::counting_semaphore<> ticked{0};
};

TEST(ThreadedExecutorTest, RunsComponentsOnWorkerThreadsAgainstTheClock) {
  SimClock clock;
  ThreadedExecutor ex(clock);
  Counter counter;
  ex.add(counter, std::chrono::milliseconds(100), "worker");
  ex.start();
  counter.ticked.acquire();  // the first tick is at t = 0
  for (int i = 1; i <= 3; ++i) {
    clock.advance(std::chrono::milliseconds(100));  // no sleeping: the clock wakes the thread
    counter.ticked.acquire();
    EXPECT_DOUBLE_EQ(toSeconds(counter.last.load()), 0.1 * i);
  }
  ex.stop();
  EXPECT_EQ(counter.ticks.load(), 4);
  EXPECT_FALSE(ex.running());
}

}  // namespace
}  // namespace parallax::mission
