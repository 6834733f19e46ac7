#pragma once
// A drone flown pose_margin.max_blind_m without good tracking: dead reckoning on the velocity
// readings alone goes no farther. It hovers; after `turn_after_s` it turns to face the most
// mapped surfaces (landmarks need texture in view), after twice that it hops vertically
// (parallax to triangulate new ones), after three times it flies back to where tracking was
// last good. Once tracking is good it goes on; after `max_wait_s` it goes on anyway, the
// margins widened by the blind flight, and stops again after another max_blind_m.
//
// Thread contract: thread-compatible; the mission thread owns it.

#include <functional>
#include <optional>
#include <string>

#include "core/map/occupancy_map.h"
#include "core/mission/flight.h"
#include "core/perception/odometry.h"
#include "core/planning/exploration_planner.h"

namespace parallax::mission {

struct TrackingRecoveryParams {
  double max_blind_m = 3.0;            // pose_margin.max_blind_m
  double turn_after_s = 2.0;           // blind_turn_after_s
  double max_wait_s = 12.0;            // max_blind_wait_s
  double blind_growth_per_m = 0.05;    // pose_margin.blind_growth_per_m: the margins' growth, for the log
  double min_height_above_home_m = 0.6;  // look_around.min_height_m: no hop below this
};

/// The heading (of 16 around `p`) whose 45-degree sector holds the most occupied voxels within
/// `radius`: where a camera finds the most mapped texture to track.
double bearingOfMostSurfaces(const map::OccupancyMap& map, const Vec3& p, double radius);

class TrackingRecovery {
 public:
  using Note = std::function<void(TimePoint, const std::string&)>;
  TrackingRecovery(const TrackingRecoveryParams& params, Note note);

  /// Every tick: the latest estimate of good quality is where the drone goes back to.
  void observe(const perception::OdometryEstimate& est);

  enum class Outcome : std::uint8_t {
    kFlying,   // tracking is good enough: fly on
    kStopped,  // flown too far blind just now: the drone hovers; its task starts over
    kWaiting,  // hovering (or turning, hopping, flying back) for tracking
    kResumed,  // tracking back, or waited long enough: plan again from a hover
  };
  /// One step at `now`; `blind_m`: the distance flown without good tracking (PoseErrorMargin).
  Outcome step(TimePoint now, const perception::OdometryEstimate& est, double blind_m, Flight& flight,
               const planning::ExplorationPlanner& planner, const trajectory::PredictedPaths& neighbours,
               const map::OccupancyMap& map, double home_z);

  int stops() const { return stops_; }
  double hoverS() const { return hover_s_; }

 private:
  enum class Stage : std::uint8_t { kHover, kTurned, kHopped, kBack };

  TrackingRecoveryParams params_;
  Note note_;
  std::optional<TimePoint> since_;  // hovering for tracking since
  Stage stage_ = Stage::kHover;
  double resume_m_ = 0.0;           // after going on blind: the blind distance of the next stop
  std::optional<Vec3> last_good_;   // the latest estimate of good quality
  int stops_ = 0;
  double hover_s_ = 0.0;            // time hovering until tracking was good again
};

}  // namespace parallax::mission
