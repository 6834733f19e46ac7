#pragma once
// Latest-value mailbox between threads: a writer publishes, readers take the newest value
// (older ones are overwritten, never queued). Values are shared immutably.
//
// Thread contract: thread-safe.

#include <cstdint>
#include <memory>
#include <mutex>

namespace parallax {

template <class T>
class LatestValue {
 public:
  void publish(std::shared_ptr<const T> value) {
    std::lock_guard lock(mutex_);
    value_ = std::move(value);
    ++version_;
  }
  void publish(T value) { publish(std::make_shared<const T>(std::move(value))); }
  std::shared_ptr<const T> get() const {
    std::lock_guard lock(mutex_);
    return value_;
  }
  std::uint64_t version() const {
    std::lock_guard lock(mutex_);
    return version_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const T> value_;  // guarded by mutex_
  std::uint64_t version_ = 0;       // guarded by mutex_
};

}  // namespace parallax
