#include "app/scripted_flight.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "app/app_context.h"
#include "core/common/errors.h"

namespace parallax::app {

void FlightOptions::addTo(CLI::App& cmd) {
  cmd.add_option("--scene", scene, "Built-in scene name or scene YAML path")->capture_default_str();
  cmd.add_option("--path", path, "square, line or circle")->capture_default_str();
  cmd.add_option("--side", side_m, "Side of the square / length of the line / diameter of the circle (m)")
      ->capture_default_str()
      ->check(finiteNumberIn(0.1, 100.0));
  cmd.add_option("--speed", speed_mps, "Flight speed (m/s)")->capture_default_str()->check(finiteNumberIn(0.05, 5.0));
}

std::vector<Leg> scriptedPath(const std::string& name, double side_m, double speed_mps) {
  const double turn_rate = 0.5;  // rad/s, rotate in place at the corners
  const double turn_s = (std::numbers::pi / 2) / turn_rate;
  std::vector<Leg> legs;
  auto straight = [&](const Vec3& dir) {
    legs.push_back({dir * speed_mps, 0.0, side_m / speed_mps});
    legs.push_back({Vec3::Zero(), 0.0, 1.0});  // settle
  };
  if (name == "square") {
    const Vec3 dirs[] = {Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitX(), -Vec3::UnitY()};
    for (const Vec3& d : dirs) {
      straight(d);
      legs.push_back({Vec3::Zero(), turn_rate, turn_s});
    }
  } else if (name == "line") {
    straight(Vec3::UnitX());
  } else if (name == "circle") {
    // Forward by one radius, then a counter-clockwise circle of radius side/2 at constant
    // speed with a matching yaw rate, always looking ahead. It stays in the square
    // [x0, x0 + side] x [y0, y0 + side] ahead-left of the start, like the square path.
    const double r = side_m / 2;
    legs.push_back({Vec3::UnitX() * speed_mps, 0.0, r / speed_mps});
    const double omega = speed_mps / r;
    const int steps = 72;
    for (int i = 0; i < steps; ++i) {
      const double a = 2 * std::numbers::pi * (i + 0.5) / steps;
      legs.push_back({Vec3(std::cos(a), std::sin(a), 0) * speed_mps, omega, (2 * std::numbers::pi / steps) / omega});
    }
  } else {
    throw InputError("--path '" + name + "': expected square, line or circle");
  }
  return legs;
}


void ScriptPilot::tick(TimePoint now) {
  inbox_.clear();
  link_.poll(inbox_);
  for (const auto& t : inbox_.telemetry) telemetry.push_back(t);
  for (const auto& f : inbox_.frames) frames.push_back(f);
  for (const auto& e : inbox_.events) {
    std::fprintf(stderr, "  event at %.2f s: %s\n", toSeconds(e.stamp), e.detail.c_str());
    if (e.kind == VehicleEvent::Kind::kCollision) ++collisions;
  }
  const FlightMode mode = telemetry.empty() ? FlightMode::kLanded : telemetry.back().mode;
  switch (phase_) {
    case Phase::kTakeOff:
      if (!sent_takeoff_) {
        link_.send(VehicleAction::kTakeOff);
        sent_takeoff_ = true;
      } else if (mode == FlightMode::kFlying) {
        phase_ = Phase::kLegs;
        leg_start_ = now;
      }
      break;
    case Phase::kLegs: {
      while (leg_ < legs_.size() && now - leg_start_ >= fromSeconds(legs_[leg_].duration_s)) {
        leg_start_ += fromSeconds(legs_[leg_].duration_s);
        ++leg_;
      }
      if (leg_ == legs_.size()) {
        link_.send(VehicleAction::kLand);
        phase_ = Phase::kLanding;
        break;
      }
      const Leg& leg = legs_[leg_];
      VelocityCommand cmd{now, leg.velocity, leg.yaw_rate};
      if (rotate_ && !telemetry.empty()) cmd.velocity_W_mps = rotationFromYaw(start_yaw_) * leg.velocity;
      link_.send(cmd);
      break;
    }
    case Phase::kLanding:
      if (mode == FlightMode::kLanded || mode == FlightMode::kCrashed) phase_ = Phase::kDone;
      break;
    case Phase::kDone: break;
  }
  if (mode == FlightMode::kCrashed) phase_ = Phase::kDone;
}

}  // namespace parallax::app
