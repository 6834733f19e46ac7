#include "core/mission/tracking_recovery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace parallax::mission {

double bearingOfMostSurfaces(const map::OccupancyMap& map, const Vec3& p, double radius) {
  constexpr int kSectors = 16;
  std::array<int, kSectors> count{};
  const map::VoxelGrid& grid = map.grid();
  const int r = static_cast<int>(std::ceil(radius / grid.resolution()));
  const map::VoxelIndex c = grid.indexOf(p);
  for (int dz = -r / 2; dz <= r / 2; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const map::VoxelIndex v = c + map::VoxelIndex(dx, dy, dz);
        if (!grid.contains(v) || map.state(v) != map::VoxelState::kOccupied) continue;
        const Vec3 d = grid.center(v) - p;
        if (d.head<2>().norm() > radius || d.head<2>().norm() < 0.3) continue;
        const double bearing = std::atan2(d.y(), d.x());
        const int sector = (static_cast<int>(std::floor(bearing / (2.0 * std::numbers::pi) * kSectors)) + kSectors) % kSectors;
        for (int k = -1; k <= 1; ++k) ++count[static_cast<std::size_t>((sector + k + kSectors) % kSectors)];
      }
  const auto best = std::max_element(count.begin(), count.end()) - count.begin();
  return wrapAngle((double(best) + 0.5) * 2.0 * std::numbers::pi / kSectors);
}

TrackingRecovery::TrackingRecovery(const TrackingRecoveryParams& params, Note note) : params_(params), note_(std::move(note)) {}

void TrackingRecovery::observe(const perception::OdometryEstimate& est) {
  if (est.quality == perception::OdometryQuality::kGood) last_good_ = est.position_W;
}

TrackingRecovery::Outcome TrackingRecovery::step(TimePoint now, const perception::OdometryEstimate& est, double blind_m,
                                                 Flight& flight, const planning::ExplorationPlanner& planner,
                                                 const trajectory::PredictedPaths& neighbours, const map::OccupancyMap& map,
                                                 double home_z) {
  char text[200];
  if (!since_) {
    if (blind_m < std::max(params_.max_blind_m, resume_m_)) return Outcome::kFlying;
    since_ = now;
    stage_ = Stage::kHover;
    ++stops_;
    std::snprintf(text, sizeof text, "flew %.2f m with tracking lost: hovering until it is back", blind_m);
    note_(now, text);
    flight.hover(est);
    return Outcome::kStopped;
  }
  const double waited = toSeconds(now - *since_);
  const double step = params_.turn_after_s;
  if (est.quality == perception::OdometryQuality::kGood) {
    hover_s_ += waited;
    std::snprintf(text, sizeof text, "tracking good again after %.1f s: replanning", waited);
    note_(now, text);
    since_.reset();
    resume_m_ = 0.0;
    return Outcome::kResumed;
  }
  const bool settled = !flight.following() || now >= flight.trajectory().end();
  if (stage_ == Stage::kHover && waited >= step) {
    // Landmarks need texture in view ...
    stage_ = Stage::kTurned;
    flight.turnInPlace(est, bearingOfMostSurfaces(map, est.position_W, 4.0));
    std::snprintf(text, sizeof text, "still no good tracking: turning to yaw %.2f, towards the most mapped surfaces", *flight.holdYaw());
    note_(now, text);
  } else if (stage_ == Stage::kTurned && waited >= 2.0 * step) {
    // ... and parallax to be triangulated: a vertical hop where the drone is.
    stage_ = Stage::kHopped;
    for (const double dz : {-0.45, 0.45}) {
      const Vec3 to = est.position_W + Vec3(0, 0, dz);
      if (to.z() < home_z + params_.min_height_above_home_m) continue;
      const planning::CheckedTrajectory t = planner.planVertical(now, flight.startState(now, est), to, &neighbours);
      if (!t.ok()) continue;
      flight.follow(t.plan.trajectory);
      std::snprintf(text, sizeof text, "still no good tracking: a vertical hop of %+.2f m for parallax", dz);
      note_(now, text);
      break;
    }
  } else if (stage_ == Stage::kHopped && settled && waited >= 3.0 * step) {
    stage_ = Stage::kBack;
    if (flight.following()) flight.hover(est);
    const planning::CheckedTrajectory t =
        last_good_ ? planner.planTo(now, flight.startState(now, est), {*last_good_, est.yaw_rad},
                                    {.free_goal_yaw = true, .relax_heading = true, .neighbours = &neighbours})
                   : planning::CheckedTrajectory{};
    if (t.ok()) {
      flight.follow(t.plan.trajectory);
      std::snprintf(text, sizeof text, "still no good tracking: back to (%.2f, %.2f, %.2f), where it was last good", last_good_->x(),
                    last_good_->y(), last_good_->z());
      note_(now, text);
    }
  } else if (stage_ == Stage::kBack && settled && flight.following()) {
    flight.hover(est);
  }
  if (waited >= params_.max_wait_s && settled) {
    // Hovering does not bring landmarks back: go on, the margins widened by the blind flight,
    // and stop again after another max_blind_m without tracking.
    since_.reset();
    resume_m_ = blind_m + params_.max_blind_m;
    std::snprintf(text, sizeof text, "no good tracking for %.0f s: going on, every margin %.2f m wider", waited,
                  params_.blind_growth_per_m * blind_m);
    note_(now, text);
    return Outcome::kResumed;
  }
  return Outcome::kWaiting;
}

}  // namespace parallax::mission
