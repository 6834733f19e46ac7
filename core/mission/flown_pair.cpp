#include "core/mission/flown_pair.h"

#include <cmath>

namespace parallax::mission {

FlownPair FlownPair::sent(const perception::DepthRequest& request, const exploration::ViewpointPair* planned, double time_s) {
  FlownPair p;
  p.uav = static_cast<int>(request.uav);
  p.kind = request.kind;
  p.frontier_id = request.frontier_id;
  if (planned) p.pair = *planned;
  p.time_s = time_s;
  p.T_W_C_reference = request.reference.T_W_C_estimate;
  p.T_W_C_other = request.other.T_W_C_estimate;
  p.request_id = request.id;
  return p;
}

FlownPair FlownPair::answered(const perception::DepthResult& r, const exploration::IntegrationTiming* integration) const {
  FlownPair done = *this;
  done.depth_ready = true;
  done.depth_ok = r.ok();
  done.detail = r.detail;
  done.valid_fraction = r.valid_fraction;
  if (integration) done.changed_voxels = integration->changed_voxels;
  if (!r.ok()) return done;
  const int s = done.preview_stride;
  done.depth_preview = DepthImage(r.depth.width() / s, r.depth.height() / s, 1);
  for (int y = 0; y < done.depth_preview.height(); ++y)
    for (int x = 0; x < done.depth_preview.width(); ++x) done.depth_preview.at(x, y) = r.depth.at(x * s, y * s);
  for (std::size_t i = 0; i < r.depth.size(); ++i) {
    const float d = r.depth.data()[i];
    if (d > 0.0f && std::isfinite(d)) ++done.surface_points;
  }
  return done;
}

}  // namespace parallax::mission
