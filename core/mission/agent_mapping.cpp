#include "core/mission/agent_mapping.h"

#include <iomanip>
#include <sstream>

namespace parallax::mission {

AgentMapping::AgentMapping(VehicleLink& link, perception::Odometry& odometry, perception::DepthEstimator& depth,
                           const geometry::CameraIntrinsics& intrinsics, AgentWorkspace& workspace)
    : odometry_(odometry), intrinsics_(intrinsics), ws_(workspace),
      writer_(workspace.map, intrinsics, workspace.params.rebuild_map_on_loop_closure),
      requests_(link, odometry, depth, writer_,
                {workspace.params.depth_for_both_views, intrinsics.width, intrinsics.height, workspace.params.still_timeout_s}) {}

void AgentMapping::send(TimePoint now, const perception::PairView& reference, const perception::PairView& other,
                        perception::PairKind kind) {
  const bool at_frontier = kind == perception::PairKind::kViewpointPair || kind == perception::PairKind::kSingleView;
  const planning::ExplorationPlan& target = ws_.target.plan;
  requests_.send(now, reference, other, kind, at_frontier ? target.frontier_id : -1, at_frontier ? &target.pair : nullptr,
                 ws_.record.flown_pairs);
}

void AgentMapping::integrate(TimePoint now) {
  AgentRecord& record = ws_.record;
  const auto on_answer = [&](const perception::DepthResult& r, const exploration::MapWriter::DepthWrite* written) {
    if (!written) {
      ++record.depth_failures[r.status];
      ws_.note(now, "depth request " + std::to_string(r.request_id) + " failed (" +
                        std::string(enumName<perception::DepthStatus>(r.status, perception::kDepthStatusNames)) + "): " + r.detail);
      return;
    }
    if (ws_.params.pose_margin.enabled) ws_.margin.stamp(r.depth, written->T_W_C, intrinsics_);
    record.integration.push_back(written->timing);
    const double res = ws_.map.map().grid().resolution();
    record.explored_m3 += double(written->timing.newly_known) * res * res * res;
    if (depth_listener_) depth_listener_(r);
    ++record.depth_images;
    ws_.replan.map_changed = true;
    clear_body_pending_ = true;
    ws_.frontier_counts.forgiveFailures();  // new depth may open the way
    const int target = ws_.target.plan.frontier_id;
    if (target >= 0) {
      const exploration::Frontier* f = ws_.map.frontiers().find(target);
      if (!f || f->dormant || ws_.map.frontiers().isCovered(target)) ws_.replan.target_changed = true;
    }
  };
  requests_.sendReady(now);
  requests_.takeAnswers(on_answer, record.flown_pairs);
}

bool AgentMapping::followLoopClosures(TimePoint now) {
  const std::span<const perception::LoopClosure> loops = odometry_.loopClosures();
  if (loops.size() <= loops_seen_) return false;
  Vec3 jump = Vec3::Zero();  // of the current estimate
  for (std::size_t i = loops_seen_; i < loops.size(); ++i) jump += loops[i].shift_W;
  ws_.record.loop_closures += static_cast<int>(loops.size() - loops_seen_);
  loops_seen_ = loops.size();
  std::ostringstream text;
  text << "loop closure: the estimate moved " << std::fixed << std::setprecision(2) << jump.norm() << " m";
  const auto rebuilt = writer_.rebuild(loops);
  if (rebuilt) {
    ++ws_.record.map_rebuilds;
    ws_.record.rebuild_ms += rebuilt->wall_ms;
    ws_.margin.forget();  // the surfaces moved: every one is old until seen again
    text << "; map rebuilt from " << rebuilt->inputs << " inputs (" << rebuilt->timing.changed_voxels << " voxels changed, "
         << std::setprecision(0) << rebuilt->wall_ms << " ms)";
    ws_.replan.map_changed = true;
    ws_.frontier_counts.forgiveFailures();
    ws_.replan.target_changed = true;
  }
  ws_.note(now, text.str());
  last_body_mark_.reset();
  // The trajectory and the hover point were planned in the old frame, next to surfaces that the
  // rebuild moved with the drone's estimate: they move with it, so the flight goes on, and the
  // next plan and the safety check use the rebuilt map.
  ws_.flight.shift(jump);
  return rebuilt.has_value();
}

void AgentMapping::writeClimb(const Vec3& home, const Vec3& top, TimePoint stamp) {
  // The take-off volume, which the operator checks is clear: a capsule of the traversed radius
  // from the ground up to that radius above the top.
  const double radius = ws_.params.traversed_radius_m;
  ws_.record.integration.push_back(writer_.writeTraversed(home, top + Vec3(0, 0, radius), radius, stamp, odometry_.loopClosures()));
}

void AgentMapping::markBodySpace(const perception::OdometryEstimate& est) {
  const AgentParams& p = ws_.params;
  if (clear_body_pending_ && p.body_solid_radius_m > 0.0) {
    writer_.writeBodyClear(est.position_W, p.body_solid_radius_m, est.stamp, odometry_.loopClosures());
  }
  clear_body_pending_ = false;
  if (p.body_clearance_radius_m <= 0.0) return;
  if (last_body_mark_ && (est.position_W - *last_body_mark_).norm() < p.body_mark_spacing_m) return;
  // Not a depth image: no timing record.
  writer_.writeTraversed(est.position_W, est.position_W, p.body_clearance_radius_m, est.stamp, odometry_.loopClosures());
  if (p.body_solid_radius_m > 0.0) writer_.writeBodyClear(est.position_W, p.body_solid_radius_m, est.stamp, odometry_.loopClosures());
  last_body_mark_ = est.position_W;
}

}  // namespace parallax::mission
