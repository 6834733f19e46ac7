#pragma once
// One drone's writes into its ExplorationMap, with the inputs kept for a rebuild after a loop
// closure of its odometry.
//
// A depth request's poses are the odometry's when the pair was sent; a closure that comes
// before its depth does moves them (`expect` notes how many closures that pose already had).
// Every input is kept with the closures its pose had, and a rebuild shifts each by the
// corrections of its time since, so that surfaces mapped during the drift join the corrected
// frame. Keeping costs memory (a depth image is 1.2 MB): it is off for maps other drones write
// too, whose inputs this writer never sees.
//
// Thread contract: thread-compatible; the mission thread owns it and the map it writes.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "core/exploration/exploration_map.h"
#include "core/geometry/camera_model.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"

namespace parallax::exploration {

class MapWriter {
 public:
  /// `keep_for_rebuild`: keep every input for rebuild() (rebuild_map_on_loop_closure).
  MapWriter(ExplorationMap& map, const geometry::CameraIntrinsics& intrinsics, bool keep_for_rebuild);

  /// A depth request sent with poses estimated for `stamp` after `loops` closures.
  void expect(std::uint64_t request_id, std::span<const perception::LoopClosure> loops, TimePoint stamp);
  /// A request that brought no depth.
  void forget(std::uint64_t request_id) { pending_.erase(request_id); }

  struct DepthWrite {
    IntegrationTiming timing;
    Pose T_W_C = Pose::Identity();  // the pose the depth went in with (corrected, aligned)
  };
  /// A request's depth, its pose moved by the closures since it was sent.
  DepthWrite writeDepth(const perception::DepthResult& result, std::span<const perception::LoopClosure> loops);
  /// Space the body flew through (ExplorationMap::integrateTraversed), its pose of `stamp`.
  IntegrationTiming writeTraversed(const Vec3& bottom, const Vec3& top, double radius, TimePoint stamp,
                                   std::span<const perception::LoopClosure> loops);
  /// Stray surfaces in the body's space freed (ExplorationMap::clearBodySpace).
  void writeBodyClear(const Vec3& centre, double radius, TimePoint stamp, std::span<const perception::LoopClosure> loops);

  struct Rebuild {
    std::size_t inputs = 0;
    IntegrationTiming timing;
    double wall_ms = 0.0;
  };
  /// The kept inputs corrected by the closures each has not had yet and the map rebuilt from
  /// them; nullopt when nothing is kept.
  std::optional<Rebuild> rebuild(std::span<const perception::LoopClosure> loops);

  bool keepsInputs() const { return keep_; }
  std::size_t keptInputs() const { return kept_.size(); }

 private:
  // What went into the map, with the odometry's closures its pose already had.
  struct KeptInput {
    MapInput input;
    std::size_t loops_known = 0;
  };
  // A request in flight: the closures known when its poses were taken, and the reference
  // frame's time (the pose its result comes back with is corrected by what came since).
  struct PendingPose {
    std::size_t loops_known = 0;
    TimePoint stamp;
  };

  void keep(const MapInput& input, std::size_t loops_known);

  ExplorationMap& map_;
  geometry::CameraIntrinsics intrinsics_;
  bool keep_;
  std::vector<KeptInput> kept_;
  std::map<std::uint64_t, PendingPose> pending_;
};

/// How far a pose estimated for `stamp`, after the first `loops_known` of `loops`, moves since.
Vec3 correctionSince(std::span<const perception::LoopClosure> loops, std::size_t loops_known, TimePoint stamp);

}  // namespace parallax::exploration
