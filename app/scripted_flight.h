#pragma once
// Scripted flights for `parallax fly` and `parallax frontiers`: open-loop velocity legs sent at
// 10 Hz through a VehicleLink, with take-off and landing.

#include <atomic>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/common/component.h"
#include "core/common/vehicle_link.h"

namespace parallax::app {

// One leg of a scripted flight: hold a velocity command for a duration.
struct Leg {
  Vec3 velocity;
  double yaw_rate;
  double duration_s;
};

/// The --scene/--path/--side/--speed options shared by the scripted-flight commands.
struct FlightOptions {
  std::string scene = "industrial";
  std::string path = "square";
  double side_m = 2.5;
  double speed_mps = 0.5;
  void addTo(CLI::App& cmd);
};

/// Legs of a named path (square, line, circle) of the given size; throws InputError.
std::vector<Leg> scriptedPath(const std::string& name, double side_m, double speed_mps);

// Sends the scripted legs at 10 Hz, rotating the ground-frame velocity of each leg with the
// yaw flown so far so that "forward" stays forward for the circle.
class ScriptPilot final : public Component {
 public:
  ScriptPilot(VehicleLink& link, std::vector<Leg> legs, bool rotate_with_yaw)
      : link_(link), legs_(std::move(legs)), rotate_(rotate_with_yaw) {}
  std::string_view name() const override { return "script"; }
  void tick(TimePoint now) override;
  bool done() const { return phase_ == Phase::kDone; }
  void setStartYaw(double yaw) { start_yaw_ = yaw; }

  std::vector<Telemetry> telemetry;
  std::vector<CameraFrame> frames;
  int collisions = 0;

 private:
  enum class Phase { kTakeOff, kLegs, kLanding, kDone };
  VehicleLink& link_;
  std::vector<Leg> legs_;
  bool rotate_;
  LinkInbox inbox_;
  std::atomic<Phase> phase_ = Phase::kTakeOff;  // read by a waiting thread in real-time runs
  bool sent_takeoff_ = false;
  std::size_t leg_ = 0;
  TimePoint leg_start_{};
  double start_yaw_ = 0.0;
};


}  // namespace parallax::app
