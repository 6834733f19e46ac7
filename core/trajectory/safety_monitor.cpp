#include "core/trajectory/safety_monitor.h"

#include <limits>

#include "core/common/params.h"

namespace parallax::trajectory {

SafetyMonitor::SafetyMonitor(const map::OccupancyMap& map, const map::Esdf& esdf, const DynamicLimits& limits, double rate_hz,
                             double yield_horizon_s)
    : map_(map), esdf_(esdf), limits_(limits), period_((checkPositive("safety_check_rate_hz", rate_hz), periodFromHz(rate_hz))),
      yield_horizon_s_(yield_horizon_s) {}

bool SafetyMonitor::due(TimePoint now) {
  if (now < next_check_) return false;
  next_check_ = now + period_;
  return true;
}

TrajectoryCheck SafetyMonitor::checkRest(TimePoint now, const Trajectory& flight, const PredictedPath& own,
                                         const PredictedPaths& neighbours, const TrajectoryCheckParams& params,
                                         const SurfaceMargin* margin) const {
  auto check = [&](const PredictedPaths& others, double horizon_s) {
    CheckScope scope;
    scope.limits = false;
    scope.field_of_view = false;
    scope.unknown_margin = false;
    scope.from_s = toSeconds(now - flight.start());
    scope.to_s = scope.from_s + horizon_s;
    scope.neighbours = &others;
    scope.margin = margin;
    return checkTrajectory(flight, map_, esdf_, limits_, params, scope);
  };
  PredictedPaths earlier, later;
  for (const PredictedPath& other : neighbours) (committedBefore(other, own) ? earlier : later).push_back(other);
  TrajectoryCheck c = check(earlier, std::numeric_limits<double>::infinity());
  if (c.ok() && !later.empty()) c = check(later, yield_horizon_s_);
  return c;
}

}  // namespace parallax::trajectory
