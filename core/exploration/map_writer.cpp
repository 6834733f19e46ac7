#include "core/exploration/map_writer.h"

#include "core/common/stopwatch.h"

namespace parallax::exploration {

Vec3 correctionSince(std::span<const perception::LoopClosure> loops, std::size_t loops_known, TimePoint stamp) {
  Vec3 d = Vec3::Zero();
  for (std::size_t i = loops_known; i < loops.size(); ++i) d += loops[i].correctionAt(stamp);
  return d;
}

MapWriter::MapWriter(ExplorationMap& map, const geometry::CameraIntrinsics& intrinsics, bool keep_for_rebuild)
    : map_(map), intrinsics_(intrinsics), keep_(keep_for_rebuild) {}

void MapWriter::expect(std::uint64_t request_id, std::span<const perception::LoopClosure> loops, TimePoint stamp) {
  pending_[request_id] = {loops.size(), stamp};
}

void MapWriter::keep(const MapInput& input, std::size_t loops_known) {
  if (keep_) kept_.push_back({input, loops_known});
}

MapWriter::DepthWrite MapWriter::writeDepth(const perception::DepthResult& r, std::span<const perception::LoopClosure> loops) {
  MapInput in;
  in.T_W_C = r.T_W_C;
  if (const auto p = pending_.find(r.request_id); p != pending_.end()) {
    in.T_W_C.translation() += correctionSince(loops, p->second.loops_known, p->second.stamp);
    in.stamp = p->second.stamp;
    pending_.erase(p);
  }
  DepthWrite out;
  out.timing = map_.integrateDepth(r.depth, in.T_W_C, intrinsics_);
  if (out.timing.alignment.applied) {
    in.T_W_C = out.timing.alignment.T_W_C;
    in.depth_scale = out.timing.alignment.scale;
  }
  out.T_W_C = in.T_W_C;
  if (keep_) {
    in.depth = std::make_shared<const DepthImage>(r.depth);
    keep(in, loops.size());
  }
  return out;
}

IntegrationTiming MapWriter::writeTraversed(const Vec3& bottom, const Vec3& top, double radius, TimePoint stamp,
                                            std::span<const perception::LoopClosure> loops) {
  MapInput in;
  in.kind = MapInput::Kind::kTraversed;
  in.bottom = bottom;
  in.top = top;
  in.radius_m = radius;
  in.stamp = stamp;
  keep(in, loops.size());
  return map_.integrateTraversed(bottom, top, radius);
}

void MapWriter::writeBodyClear(const Vec3& centre, double radius, TimePoint stamp, std::span<const perception::LoopClosure> loops) {
  MapInput in;
  in.kind = MapInput::Kind::kBodyClear;
  in.bottom = centre;
  in.radius_m = radius;
  in.stamp = stamp;
  keep(in, loops.size());
  map_.clearBodySpace(centre, radius);
}

std::optional<MapWriter::Rebuild> MapWriter::rebuild(std::span<const perception::LoopClosure> loops) {
  if (!keep_ || kept_.empty()) return std::nullopt;
  std::vector<MapInput> inputs;
  inputs.reserve(kept_.size());
  for (KeptInput& k : kept_) {
    k.input.shift(correctionSince(loops, k.loops_known, k.input.stamp));
    k.loops_known = loops.size();
    inputs.push_back(k.input);
  }
  const auto t0 = SteadyClock::now();
  Rebuild out;
  out.inputs = inputs.size();
  out.timing = map_.rebuild(inputs, intrinsics_);
  out.wall_ms = msSince(t0);
  return out;
}

}  // namespace parallax::exploration
