#pragma once
// When each voxel of a map was last seen as a surface by one drone: the reading of that
// drone's odometer (metres of estimated flight, plus a time term) when one of its depth
// images hit the voxel. A pose estimate drifts with the flight: a surface mapped just now sits
// where the drone now thinks it is, one mapped many metres ago may be off by the drift since.
// The planner's clearance from a surface grows with that difference (PoseErrorMargin).
//
// One per drone: surfaces another drone mapped carry that drone's drift, not this one's, and
// are never stamped here (they count as old).
//
// Thread contract: thread-compatible; the drone's mission thread writes and reads it.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "core/common/image.h"
#include "core/common/pose.h"
#include "core/geometry/camera_model.h"
#include "core/map/occupancy_map.h"

namespace parallax::map {

class SurfaceStamps {
 public:
  explicit SurfaceStamps(const OccupancyMap& map);

  /// Stamps the voxels the image's surface points fall in (the map's pixel step, its range and
  /// its hit nudge, as OccupancyMap::insertDepth hits them) with `odometer_m`.
  void stampDepth(const DepthImage& depth, const Pose& T_W_C, const geometry::CameraIntrinsics& intrinsics, double odometer_m);
  /// The latest stamp of the occupied voxels within one voxel of `p` (nullopt: none is stamped).
  std::optional<double> latestNear(const Vec3& p) const;
  /// Forgets every stamp (a rebuild moved the surfaces).
  void clear();

 private:
  const OccupancyMap& map_;
  std::vector<float> odometer_;  // per voxel address; NaN: never stamped
};

}  // namespace parallax::map
