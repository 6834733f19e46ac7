#pragma once
// A unit of periodic work (simulator step, link polling, planner, controller, recorder).
// Components are written once and do not know which executor runs them: they read time only
// from the `now` they are given and talk to each other through mailboxes (latest_value.h).

#include <cstdint>
#include <string_view>

#include "core/common/time.h"

namespace parallax {

class Component {
 public:
  virtual ~Component() = default;
  virtual std::string_view name() const = 0;
  virtual void tick(TimePoint now) = 0;
};

/// Wall time a component spent in tick(), for the timing report. Never drives behaviour.
struct ComponentTiming {
  std::string_view name;
  std::uint64_t ticks = 0;
  double total_wall_s = 0.0;
  double max_wall_s = 0.0;
};

}  // namespace parallax
