#include "core/common/clock.h"

#include "core/common/check.h"

namespace parallax {

TimePoint SimClock::now() const {
  std::lock_guard lock(mutex_);
  return now_;
}

bool SimClock::waitUntil(TimePoint t, std::stop_token stop) {
  std::unique_lock lock(mutex_);
  return changed_.wait(lock, stop, [&] { return now_ >= t; });
}

void SimClock::advance(Duration d) {
  PARALLAX_CHECK(d.count() >= 0);
  {
    std::lock_guard lock(mutex_);
    now_ += d;
  }
  changed_.notify_all();
}

void SimClock::advanceTo(TimePoint t) {
  {
    std::lock_guard lock(mutex_);
    PARALLAX_CHECK(t >= now_);
    now_ = t;
  }
  changed_.notify_all();
}

WallClock::WallClock(double speed)
    : anchor_wall_(Steady::now()), anchor_mission_(TimePoint{}), speed_(speed) {
  PARALLAX_CHECK(speed > 0.0);
}

TimePoint WallClock::nowLocked() const {
  const auto elapsed = std::chrono::duration<double>(Steady::now() - anchor_wall_).count();
  return anchor_mission_ + fromSeconds(elapsed * speed_);
}

TimePoint WallClock::now() const {
  std::lock_guard lock(mutex_);
  return nowLocked();
}

bool WallClock::waitUntil(TimePoint t, std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    const TimePoint current = nowLocked();
    if (current >= t) return true;
    const auto wall_wait = std::chrono::duration<double>(toSeconds(t - current) / speed_);
    changed_.wait_for(lock, stop, std::chrono::duration_cast<Steady::duration>(wall_wait),
                      [] { return false; });
  }
  return false;
}

void WallClock::setSpeed(double speed) {
  PARALLAX_CHECK(speed > 0.0);
  {
    std::lock_guard lock(mutex_);
    anchor_mission_ = nowLocked();
    anchor_wall_ = Steady::now();
    speed_ = speed;
  }
  changed_.notify_all();
}

double WallClock::speed() const {
  std::lock_guard lock(mutex_);
  return speed_;
}

}  // namespace parallax
