#include "core/mission/link_intake.h"

namespace parallax::mission {

LinkIntake::LinkIntake(VehicleLink& link, perception::Odometry& odometry, AgentWorkspace& workspace)
    : link_(link), odometry_(odometry), ws_(workspace) {}

bool LinkIntake::poll(TimePoint now, const OnFrame& on_frame) {
  inbox_.clear();
  link_.poll(inbox_);
  for (const Telemetry& t : inbox_.telemetry) {
    telemetry_ = t;
    try {
      odometry_.addTelemetry(t);
    } catch (const std::exception& e) {
      odometryError(now, "a reading", e);
    }
  }
  for (const CameraFrame& f : inbox_.frames) {
    try {
      odometry_.addFrame(f);
    } catch (const std::exception& e) {
      odometryError(now, "frame " + std::to_string(f.sequence), e);
      continue;
    }
    on_frame(f);
  }
  for (const VehicleEvent& e : inbox_.events) {
    if (e.kind == VehicleEvent::Kind::kCollision) {
      ++ws_.record.collisions;
      ws_.note(now, "collision: " + e.detail);
    }
  }
  return telemetry_ && telemetry_->mode == FlightMode::kCrashed;
}

void LinkIntake::odometryError(TimePoint now, std::string_view input, const std::exception& e) {
  ++ws_.record.odometry_errors;
  ws_.note(now, "odometry failed on " + std::string(input) + ": " + e.what());
}

}  // namespace parallax::mission
