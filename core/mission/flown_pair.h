#pragma once
// A viewpoint pair as flown: what the planner asked for, where the two views were taken (the
// odometry's estimate), and what depth came back — the viewpoint-pair inspector's material
// for "why did this pair give a bad depth map?".
//
// Thread contract: a value type; the agent publishes each state as a new shared_ptr<const>.

#include <cstdint>
#include <string>

#include "core/common/image.h"
#include "core/common/pose.h"
#include "core/exploration/exploration_map.h"
#include "core/exploration/viewpoint_pair.h"
#include "core/perception/depth_estimator.h"

namespace parallax::mission {

struct FlownPair {
  int uav = 0;
  int frontier_id = -1;                // -1: not at a frontier (take-off, look-around, periodic)
  perception::PairKind kind = perception::PairKind::kViewpointPair;
  exploration::ViewpointPair pair;     // as planned (meaningful when frontier_id >= 0)
  double time_s = 0.0;                 // when the second view was captured
  Pose T_W_C_reference = Pose::Identity();  // the view the depth is for
  Pose T_W_C_other = Pose::Identity();
  std::uint64_t request_id = 0;
  // Once the depth estimator answered:
  bool depth_ready = false;
  bool depth_ok = false;
  std::string detail;                  // why not ok
  DepthImage depth_preview;            // every preview_stride-th pixel (m; 0: no estimate, +inf: free ray)
  int preview_stride = 4;
  double valid_fraction = 0.0;
  std::size_t surface_points = 0;      // pixels with a surface: the points that went into the map
  std::size_t changed_voxels = 0;      // map voxels the image changed

  /// The pair of `request` as sent at `time_s` (`planned`: its planned pair at a frontier).
  static FlownPair sent(const perception::DepthRequest& request, const exploration::ViewpointPair* planned, double time_s);
  /// This pair once `result` came back (`integration`: what its depth did to the map).
  FlownPair answered(const perception::DepthResult& result, const exploration::IntegrationTiming* integration) const;
};

}  // namespace parallax::mission
