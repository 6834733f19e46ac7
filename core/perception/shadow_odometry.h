#pragma once
// An Odometry that flies on one estimator and feeds a second, the shadow, exactly the same
// telemetry and frames. The shadow's estimates never reach the planner, the controller or the
// map, so the flight does not depend on them: variants of an estimator (parameters, code) are
// compared on identical flights instead of on missions that diverge at the first difference
// (`parallax run --odometry shadow`: the oracle flies, the VIO is scored).
//
// Thread contract: as Odometry (the mission's thread).

#include <memory>
#include <vector>

#include "core/perception/odometry.h"

namespace parallax::perception {

class ShadowedOdometry final : public Odometry {
 public:
  ShadowedOdometry(std::unique_ptr<Odometry> primary, std::unique_ptr<Odometry> shadow)
      : primary_(std::move(primary)), shadow_(std::move(shadow)) {}

  std::string_view name() const override { return primary_->name(); }
  void addTelemetry(const Telemetry& telemetry) override {
    primary_->addTelemetry(telemetry);
    shadow_->addTelemetry(telemetry);
  }
  void addFrame(const CameraFrame& frame) override {
    primary_->addFrame(frame);
    shadow_->addFrame(frame);
    if (auto e = shadow_->latest()) track_.push_back(*e);
  }
  std::optional<OdometryEstimate> latest() const override { return primary_->latest(); }
  std::optional<OdometryEstimate> predicted(TimePoint now) const override { return primary_->predicted(now); }
  std::optional<Pose> cameraPoseOfFrame(std::uint64_t sequence) const override { return primary_->cameraPoseOfFrame(sequence); }

  const Odometry& shadow() const { return *shadow_; }
  /// The shadow's estimate after every frame.
  const std::vector<OdometryEstimate>& shadowTrack() const { return track_; }

 private:
  std::unique_ptr<Odometry> primary_;
  std::unique_ptr<Odometry> shadow_;
  std::vector<OdometryEstimate> track_;
};

}  // namespace parallax::perception
