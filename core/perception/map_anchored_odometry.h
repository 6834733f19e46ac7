#pragma once
// Visual odometry held to the map it builds: every keyframe's landmarks are registered to the
// map's surfaces, and the horizontal offset that makes them fit is carried as a correction of
// every estimate. (Beyond the paper, whose VIO has an IMU and runs open-loop on the map.)
//
// Why: without an IMU the VIO drifts 0.2–0.45 m over a few hundred seconds (industrial, seeds
// 1–2), while the map keeps each surface where the drift of its time put it. A drone flying
// back past a surface mapped earlier then meets it 0.25 m sooner than it believes, which is
// more than the planner's margin (docs/benchmarks.md, "The full pipeline's collisions"). The
// landmarks a keyframe sees are triangulated in the estimate's frame, so their offset from the
// mapped surfaces is the drift since those surfaces were mapped: a scan-to-map match, as a
// LiDAR odometry does, with the VIO's sparse points as the scan.
//
// The correction is a random walk in (x, y) with a Kalman filter on it:
//   predict  P ← P + q² Δt I             (q: drift_sigma_m_per_sqrt_s, Δt since the last fix)
//   update   K = P (P + R)⁻¹, o ← o + K δ, P ← (I − K) P
// δ: the fit's translation (map::alignPointsToMap with the height and yaw held: the barometer
// and the compass give those), R: the inverse of what the matched points say about it. An
// innovation beyond `gate_sigma` of P + R is refused (a wrong match, or surfaces mapped twice).
// The VIO itself is not changed: the offset applies to its outputs, so the relative pose of
// two of its frames (a pair's baseline) stays its own, and its internal state, gauge and
// recognised landmarks stay consistent.
//
// Thread contract: as Odometry (the mission's thread, which also writes the map).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/params.h"
#include "core/map/depth_alignment.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"
#include "core/perception/odometry.h"

namespace parallax::perception {

struct MapAnchorParams {
  bool enabled = false;
  double drift_sigma_m_per_sqrt_s = 0.02;  // q: how fast the VIO's horizontal drift may grow
  double min_interval_s = 1.0;             // between registrations
  double max_range_m = 6.0;                // landmarks farther from the camera are left out (depth error)
  double gate_sigma = 3.0;                 // innovation gate (Mahalanobis, 2-D)
  double max_step_m = 0.05;                // the largest change of the offset in one update
  bool keep_trace = false;                 // one record per registration (map_anchor.csv)
  map::DepthAlignmentParams fit = defaultFit();

  static map::DepthAlignmentParams defaultFit();
  void visit(ParamVisitor& v);
  void validate() const;
};

struct MapAnchorStats {
  int registrations = 0;  // keyframes whose structure was matched against the map
  int applied = 0;        // ... that moved the offset
  int too_few = 0;        // refused: too few landmarks near mapped surfaces
  int gated = 0;          // refused by the innovation gate or the fit's own limits
  long points = 0;        // landmarks offered, over all registrations
  long matched = 0;       // ... of them near a mapped surface
  double max_offset_m = 0.0;  // the largest correction so far (the current one: offset())
};

/// One registration, for studying what the correction did after a mission.
struct MapAnchorRecord {
  double stamp_s = 0.0;
  int points = 0;                         // landmarks offered (in range)
  int matches = 0;                        // near a mapped surface
  bool applied = false;
  Eigen::Vector2d fit = Eigen::Vector2d::Zero();     // the fit's translation (the innovation)
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // after the update
  double sigma_m = 0.0;                   // √ of the offset covariance's trace, before the update
};

class MapAnchoredOdometry final : public perception::Odometry {
 public:
  MapAnchoredOdometry(std::unique_ptr<perception::Odometry> inner, const map::OccupancyMap& map, const map::Esdf& esdf,
                      const MapAnchorParams& params);

  std::string_view name() const override { return inner_->name(); }
  void addTelemetry(const Telemetry& telemetry) override { inner_->addTelemetry(telemetry); }
  void addFrame(const CameraFrame& frame) override;
  std::optional<perception::OdometryEstimate> latest() const override;
  std::optional<perception::OdometryEstimate> predicted(TimePoint now) const override;
  std::optional<Pose> cameraPoseOfFrame(std::uint64_t sequence) const override;
  std::optional<perception::TrackedStructure> trackedStructure() const override;
  std::span<const perception::LoopClosure> loopClosures() const override { return inner_->loopClosures(); }

  const MapAnchorStats& stats() const { return stats_; }
  const std::vector<MapAnchorRecord>& trace() const { return trace_; }
  Vec3 offset() const { return Vec3(offset_.x(), offset_.y(), 0.0); }

 private:
  void registerToMap(const perception::TrackedStructure& structure);  // after the start's frame (last_predict_ set)
  bool update(const map::DepthAlignment& fit);  // the Kalman update; false when gated

  std::unique_ptr<perception::Odometry> inner_;
  const map::OccupancyMap& map_;
  const map::Esdf& esdf_;
  MapAnchorParams params_;
  Eigen::Vector2d offset_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Zero();  // the start is known
  std::optional<TimePoint> last_predict_;
  std::optional<TimePoint> last_registration_;
  std::uint64_t last_keyframe_ = 0;
  MapAnchorStats stats_;
  std::vector<MapAnchorRecord> trace_;
};

}  // namespace parallax::perception
