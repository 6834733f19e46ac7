#pragma once
// What one drone flies now: a trajectory it follows or a point it holds, and the control loop
// that turns either into velocity commands on its link (at the controller's rate, rounded
// to 0.1 m/s by the controller).
//
// The check a trajectory was accepted with travels with it (`heldTo`): the safety monitor holds
// an escape or a narrow way to the check it passed, not the planner's default. Each new
// trajectory or hold calls the new-path callback, so that a drone planning later in the same
// tick already sees it (fleets).
//
// Thread contract: thread-compatible; the mission thread owns it.

#include <functional>
#include <optional>

#include "core/common/time.h"
#include "core/common/vehicle_link.h"
#include "core/eval/metrics.h"
#include "core/perception/odometry.h"
#include "core/trajectory/controller.h"
#include "core/trajectory/trajectory.h"
#include "core/trajectory/trajectory_check.h"
#include "core/trajectory/trajectory_optimizer.h"

namespace parallax::mission {

/// When a drone counts as at the end of its trajectory (a capture's tolerances).
struct ArrivalTolerance {
  double position_m = 0.15;
  double yaw_rad = 0.1;
  double speed_mps = 0.15;
  double timeout_s = 3.0;  // at the end this long: arrived anyway
};

class Flight {
 public:
  Flight(VehicleLink& link, const trajectory::ControllerParams& params);

  /// Called after every new trajectory, hold and shift.
  void setNewPathCallback(std::function<void()> callback) { on_new_path_ = std::move(callback); }

  /// Follow `t` from its start; `held_to`: the check it passed, when not the planner's own.
  void follow(const trajectory::Trajectory& t, std::optional<trajectory::TrajectoryCheckParams> held_to = std::nullopt);
  /// Hold where the estimate is, at its yaw.
  void hover(const perception::OdometryEstimate& est);
  /// Turn on the spot to `yaw` (holding here first when not holding).
  void turnInPlace(const perception::OdometryEstimate& est, double yaw);
  /// No more trajectory (landing: the drone's own autopilot takes over).
  void stopFollowing() { following_ = false; }
  /// The estimate jumped by `d_W` (a loop closure): the trajectory and hold move with it.
  void shift(const Vec3& d_W);

  /// Following a trajectory (even one that has ended), not holding a point.
  bool following() const { return following_; }
  bool holding() const { return hold_.has_value(); }
  /// On a trajectory and not holding: what the drone flies while not paused.
  bool onTrajectory() const { return following_ && !hold_; }
  std::optional<double> holdYaw() const { return hold_ ? std::optional<double>(hold_->yaw) : std::nullopt; }
  const trajectory::Trajectory& trajectory() const { return trajectory_; }
  /// When the current trajectory or hold began (PredictedPath::since).
  TimePoint since() const { return since_; }
  const std::optional<trajectory::TrajectoryCheckParams>& heldTo() const { return held_to_; }

  /// At the trajectory's end and settled there within `tol`, or there for tol.timeout_s.
  bool arrived(TimePoint now, const perception::OdometryEstimate& est, const ArrivalTolerance& tol) const;
  /// Where a plan made now starts: on the trajectory being flown, or at rest at the estimate.
  trajectory::StartState startState(TimePoint now, const perception::OdometryEstimate& est) const;

  /// A control step when one is due: the trajectory's reference (or the hold's, when paused
  /// or holding) to a velocity command on the link; its sample is appended to `commanded`.
  void control(TimePoint now, const perception::OdometryEstimate& est, bool paused, const Vec3& measured_velocity,
               std::vector<eval::CommandSample>& commanded);

 private:
  struct Hold {
    Vec3 position;
    double yaw;
  };
  void newPath() {
    if (on_new_path_) on_new_path_();
  }

  VehicleLink& link_;
  trajectory::TrajectoryController controller_;
  double rate_hz_;
  std::function<void()> on_new_path_;
  trajectory::Trajectory trajectory_;
  bool following_ = false;
  std::optional<Hold> hold_;
  TimePoint since_{};
  std::optional<trajectory::TrajectoryCheckParams> held_to_;
  TimePoint last_control_{};
  TimePoint next_control_{};
};

}  // namespace parallax::mission
