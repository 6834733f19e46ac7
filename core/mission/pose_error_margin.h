#pragma once
// The clearance a drone on estimated poses keeps from each mapped surface, following its
// estimator's uncertainty (docs/exploration.md, "Clearance on estimated poses").
//
// A surface is mapped where the drone's estimate was when its depth came in. Against it, what
// matters is the drift between then and now, not the estimate's total error: a doorway's jambs
// mapped on the approach sit where the drone now thinks it is, a wall mapped 40 m of flight
// ago may be off by 0.3 m. So each voxel carries the reading of a drift proxy when this drone
// last saw it as a surface (map::SurfaceStamps), and the margin to it is
//
//   m = fresh_m + (D_now - D_seen),  D = growth_per_m x (metres flown) + growth_per_s x (seconds),
//
// capped at max_m, which is also the margin of surfaces this drone has no stamp for (another
// drone's, or a rebuilt map's). Flight with tracking lost (the estimator's quality kLost: no
// visual correction for lost_after_s, dead reckoning on the DJI velocity readings) adds
// blind_growth_per_m per metre to every margin, and past max_blind_m the drone must stop
// (ExplorationAgent). Degraded tracking (few landmarks, still corrections) counts as flight.
//
// A stale copy of a surface (mapped at an older drift, not yet carved away) nearer than the
// fresh one gets the fresh one's stamp when both share a voxel's neighbourhood, else its own,
// larger margin: either way the clearance to the real surface is at least the fresh margin.
//
// Thread contract: thread-compatible; the drone's mission thread owns it.

#include <optional>

#include "core/common/params.h"
#include "core/map/surface_stamps.h"
#include "core/perception/odometry.h"
#include "core/trajectory/clearance.h"

namespace parallax::mission {

struct PoseMarginParams {
  bool enabled = false;               // the mission turns it on for estimated odometry
  double fresh_m = 0.05;              // a surface seen just now: the depth's and the pose's short-term error
  double growth_per_m = 0.02;         // the drift per metre flown since the surface was last seen
  double growth_per_s = 0.0005;       // ... and per second (the readings' drift while hovering)
  double max_m = 0.25;                // the cap, and the margin of surfaces without a stamp
  double blind_growth_per_m = 0.1;    // per metre flown with tracking lost, on every surface
  double max_blind_m = 1.0;           // the drone stops after this much flight with tracking lost

  void visit(ParamVisitor& v);
  void validate() const;
};

class PoseErrorMargin final : public trajectory::SurfaceMargin {
 public:
  PoseErrorMargin(const map::OccupancyMap& map, const PoseMarginParams& params);

  /// The latest estimate: the drift proxy and the flight without good tracking advance.
  void update(const perception::OdometryEstimate& estimate);
  /// A depth image this drone put into the map, with the pose it went in with.
  void stamp(const DepthImage& depth, const Pose& T_W_C, const geometry::CameraIntrinsics& intrinsics);
  /// Every surface becomes old (a rebuild moved them).
  void forget() { stamps_.clear(); }
  /// While set, every surface counts as seen just now: what the planner could reach were the
  /// way seen again at close range (the agent's approach to a narrow passage).
  void assumeFresh(bool fresh) { assume_fresh_ = fresh; }

  double at(const Vec3& surface) const override;
  double maximum() const override;
  /// Metres flown with tracking lost since it was last good.
  double blindDistance() const { return blind_m_; }
  double drift() const { return drift_m_; }
  const PoseMarginParams& params() const { return params_; }

 private:
  double blindTerm() const { return params_.blind_growth_per_m * blind_m_; }

  PoseMarginParams params_;
  map::SurfaceStamps stamps_;
  std::optional<perception::OdometryEstimate> last_;
  double drift_m_ = 0.0;  // D above
  double blind_m_ = 0.0;
  bool assume_fresh_ = false;
};

}  // namespace parallax::mission
