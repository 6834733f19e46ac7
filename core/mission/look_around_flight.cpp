#include "core/mission/look_around_flight.h"

#include <cmath>
#include <cstdio>

namespace parallax::mission {

LookAroundFlight::LookAroundFlight(const LookAroundParams& params, const ArrivalTolerance& arrival, Note note, Submit submit)
    : params_(params), arrival_(arrival), note_(std::move(note)), submit_(std::move(submit)) {}

bool LookAroundFlight::start(TimePoint now, const perception::OdometryEstimate& est, bool skip_first, double floor_z,
                             std::string_view why, Flight& flight) {
  for (const Vec3& p : scanned_places_)
    if ((p - est.position_W).norm() < params_.place_radius_m) return false;
  scanned_places_.push_back(est.position_W);
  scan_.emplace(est.position_W, est.yaw_rad, skip_first, floor_z, params_);
  if (scan_->step() == LookAround::Step::kDone) {
    scan_.reset();
    return false;
  }
  ++scans_;
  flight.hover(est);
  step_since_ = now;
  note_(now, "looking around " + std::string(why) + ": " + std::to_string(scan_->headingsLeft()) + " headings");
  return true;
}

void LookAroundFlight::cancel() {
  scan_.reset();
  first_.reset();
}

void LookAroundFlight::advance(TimePoint now) {
  scan_->next();
  step_since_ = now;
}

LookAroundFlight::Step LookAroundFlight::step(TimePoint now, const perception::OdometryEstimate& est, bool stopped, Flight& flight,
                                              ViewCapture& capture, const planning::ExplorationPlanner& planner,
                                              const trajectory::PredictedPaths& neighbours) {
  Step out;
  LookAround& scan = *scan_;
  switch (scan.step()) {
    case LookAround::Step::kTurn: {
      // A turn on the spot while hovering: the yaw of the hold point, which the controller turns to.
      flight.turnInPlace(est, scan.yaw());
      const bool turned =
          std::abs(angleDiff(est.yaw_rad, scan.yaw())) <= arrival_.yaw_rad && est.velocity_W.norm() <= arrival_.speed_mps;
      if (turned || toSeconds(now - step_since_) >= params_.turn_timeout_s) {
        capture.captureFrom(now);
        advance(now);
      }
      break;
    }
    case LookAround::Step::kCaptureFirst: {
      if (!capture.ready()) break;
      first_ = capture.take();
      const planning::CheckedTrajectory t = planner.planVertical(now, flight.startState(now, est), scan.hopGoal(est.position_W), &neighbours);
      if (!t.ok()) {
        char text[200];
        const Vec3 goal = scan.hopGoal(est.position_W);
        std::snprintf(text, sizeof text, "look-around: no vertical hop from %.2f m to %.2f m at yaw %.2f (%s)", est.position_W.z(),
                      goal.z(), scan.yaw(), t.detail.c_str());
        note_(now, text);
        first_.reset();
        scan.skipHeading();
        step_since_ = now;
        break;
      }
      char text[120];
      std::snprintf(text, sizeof text, "look-around: yaw %.2f, from %.2f m to %.2f m", scan.yaw(), est.position_W.z(),
                    t.plan.trajectory.at(t.plan.trajectory.duration()).position.z());
      note_(now, text);
      flight.follow(t.plan.trajectory);
      advance(now);
      break;
    }
    case LookAround::Step::kHop:
      if (stopped || !flight.following()) {  // stopped by the safety monitor: this heading is given up
        out.stop_handled = true;
        first_.reset();
        flight.hover(est);
        scan.skipHeading();
        step_since_ = now;
        break;
      }
      if (flight.arrived(now, est, arrival_)) {
        flight.hover(est);
        flight.turnInPlace(est, scan.yaw());
        capture.captureFrom(now);
        advance(now);
      }
      break;
    case LookAround::Step::kCaptureSecond:
      if (!capture.ready()) break;
      submit_(now, *first_, *capture.take());
      ++pairs_;
      first_.reset();
      advance(now);
      if (scan.step() == LookAround::Step::kDone && scan.awayFromHeight(est.position_W)) {
        scan.back();
        const planning::CheckedTrajectory t = planner.planVertical(now, flight.startState(now, est), scan.backGoal(est.position_W), &neighbours);
        if (t.ok()) flight.follow(t.plan.trajectory);
        else advance(now);  // planning starts from here
      }
      break;
    case LookAround::Step::kBack:
      if (stopped || !flight.following() || flight.arrived(now, est, arrival_)) {
        out.stop_handled = true;
        flight.hover(est);
        advance(now);
      }
      break;
    case LookAround::Step::kDone: break;
  }
  if (scan.step() == LookAround::Step::kDone) {
    scan_.reset();
    out.done = true;
  }
  return out;
}

}  // namespace parallax::mission
