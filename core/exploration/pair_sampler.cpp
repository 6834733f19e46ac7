#include "core/exploration/pair_sampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace parallax::exploration {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

void PairSamplerParams::visit(ParamVisitor& v) {
  visitEnum<SamplingMode>(v, "mode", mode, kSamplingModeNames);
  visitEnum<PairEvaluation>(v, "evaluation", evaluation, kPairEvaluationNames);
  visitGroup(v, "reconstructability", reconstructability);
  v.value("ring_min_radius_m", ring_min_radius_m, ParamRange::positive());
  v.value("ring_max_radius_m", ring_max_radius_m);
  v.value("ring_count", ring_count, ParamRange::between(1, 20));
  v.value("ring_step_deg", ring_step_deg, ParamRange::between(1.0, 180.0));
  v.value("height_offsets_m", height_offsets_m);
  v.value("yaw_offsets_deg", yaw_offsets_deg);
  v.value("lattice_step_m", lattice_step_m);
  v.value("lattice_height_offsets_m", lattice_height_offsets_m);
  v.value("line_offsets_m", line_offsets_m);
  v.value("line_step_m", line_step_m, ParamRange::positive());
  v.value("line_extension_m", line_extension_m, ParamRange::nonNegative());
  v.value("line_height_offsets_m", line_height_offsets_m);
  v.value("line_yaw_towards_frontier", line_yaw_towards_frontier);
  v.value("line_min_score", line_min_score, ParamRange::between(0.0, 1.0));
  v.value("min_baseline_m", min_baseline_m, ParamRange::positive());
  v.value("max_baseline_m", max_baseline_m);
  v.value("clearance_m", clearance_m, ParamRange::nonNegative());
  v.value("unknown_clearance_m", unknown_clearance_m, ParamRange::nonNegative());
  v.value("min_height_m", min_height_m);
  v.value("ceiling_margin_m", ceiling_margin_m);
  v.value("max_range_m", max_range_m, ParamRange::positive());
  v.value("fov_margin_deg", fov_margin_deg, ParamRange::between(0.0, 30.0));
  v.value("min_visible_fraction", min_visible_fraction, ParamRange::between(0.0, 1.0));
  v.value("min_visible_cells", min_visible_cells, ParamRange::between(1, 10000));
  v.value("min_score", min_score, ParamRange::between(0.0, 1.0));
  v.value("max_candidates", max_candidates, ParamRange::between(2, 1000));
  v.value("pairs_kept", pairs_kept, ParamRange::between(1, 100));
}

void PairSamplerParams::validate() const {
  validateGroup("reconstructability", reconstructability);
  checkRange("ring_max_radius_m", ring_max_radius_m, ring_min_radius_m, 20.0);
  checkThat(!yaw_offsets_deg.empty(), "yaw_offsets_deg", "needs at least one offset");
  checkThat(!height_offsets_m.empty(), "height_offsets_m", "needs at least one offset");
  checkThat(lattice_step_m == 0.0 || lattice_step_m >= 0.05, "lattice_step_m", "0 (off) or at least 0.05 m");
  checkThat(lattice_step_m == 0.0 || !lattice_height_offsets_m.empty(), "lattice_height_offsets_m",
            "needs at least one offset when the lattice is on");
  checkThat(!line_offsets_m.empty(), "line_offsets_m", "needs at least one offset");
  checkThat(!line_height_offsets_m.empty(), "line_height_offsets_m", "needs at least one offset");
  checkRange("max_baseline_m", max_baseline_m, min_baseline_m, 20.0);
}

PairSampler::PairSampler(const map::OccupancyMap& map, const map::Esdf& esdf,
                         const geometry::CameraIntrinsics& camera, double gimbal_pitch_down_rad,
                         const PairSamplerParams& params)
    : map_(map), esdf_(esdf), camera_(camera), gimbal_pitch_(gimbal_pitch_down_rad), params_(params) {
  validateParams(params_);
}

bool PairSampler::validPosition(const Vec3& p) const {
  const map::VoxelGrid& g = map_.grid();
  if (p.z() < params_.min_height_m || p.z() > g.maxCorner().z() - params_.ceiling_margin_m) return false;
  if (!g.containsPoint(p)) return false;
  if (map_.stateAt(p) != map::VoxelState::kFree) return false;
  if (esdf_.distance(p) < params_.clearance_m) return false;
  // The planner's rules, so that every viewpoint is a valid goal for the yaw-aware A*: the box
  // walls and ceiling count as obstacles, and no unknown space along the axes.
  if (map_.boundaryDistance(p) < params_.clearance_m) return false;
  if (map_.unknownWithin(p, params_.unknown_clearance_m)) return false;
  // No unknown voxel within the clearance (FUEL: +-2 voxels in x, y and +-1 in z).
  const int r = static_cast<int>(std::floor(params_.unknown_clearance_m / g.resolution()));
  const int rz = std::max(0, r / 2);
  const map::VoxelIndex c = g.indexOf(p);
  for (int dz = -rz; dz <= rz; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const map::VoxelIndex v = c + map::VoxelIndex(dx, dy, dz);
        if (g.contains(v) && map_.state(v) == map::VoxelState::kUnknown) return false;
      }
  return true;
}

bool PairSampler::lineOfSight(const Vec3& from, const Vec3& to) const {
  // Samples at half-voxel spacing, skipping the voxel of each end: the frontier cell itself is
  // next to unknown space and the viewpoint's voxel is known free.
  const double res = map_.grid().resolution();
  const Vec3 d = to - from;
  const double len = d.norm();
  const int steps = static_cast<int>(len / (0.5 * res));
  const map::VoxelIndex start = map_.grid().indexOf(from), end = map_.grid().indexOf(to);
  for (int i = 1; i < steps; ++i) {
    const Vec3 p = from + d * (double(i) / steps);
    const map::VoxelIndex v = map_.grid().indexOf(p);
    if (v == start || v == end) continue;
    if (map_.state(v) != map::VoxelState::kFree) return false;
  }
  return true;
}

std::vector<std::uint16_t> PairSampler::visibleCells(const FrontierGeometry& f, const Vec3& p, double yaw) const {
  const Pose T_C_W = cameraPoseFromBody(p, yaw, gimbal_pitch_).inverse();
  const double margin_px = params_.fov_margin_deg * kDeg * camera_.intrinsics().fx;
  std::vector<std::uint16_t> out;
  for (std::size_t i = 0; i < f.cells.size(); ++i) {
    const Vec3 p_C = T_C_W * f.cells[i];
    if (p_C.z() < 0.1 || p_C.norm() > params_.max_range_m) continue;
    const auto px = camera_.project(p_C);
    if (!px || !camera_.inImage(*px, margin_px)) continue;
    if (!lineOfSight(f.cells[i], p)) continue;
    out.push_back(static_cast<std::uint16_t>(i));
  }
  return out;
}

bool PairSampler::hasFallbacks() const {
  return params_.mode == SamplingMode::kCombined && params_.evaluation != PairEvaluation::kNone;
}

bool PairSampler::latticeEnabled() const { return hasFallbacks() && params_.lattice_step_m > 0.0; }

std::vector<ViewpointPair> PairSampler::reconstructable(std::vector<ViewpointPair> pairs) const {
  // Pairs below the minimum score do not make the frontier reconstructable.
  std::erase_if(pairs, [&](const ViewpointPair& p) { return p.score.h < minScore(p.sampled_by); });
  return pairs;
}

double PairSampler::minScore(SamplingMode mode) const {
  return mode == SamplingMode::kLine ? params_.line_min_score : params_.min_score;
}

bool PairSampler::enoughCoverage(const FrontierGeometry& f, std::size_t visible) const {
  return visible >= static_cast<std::size_t>(params_.min_visible_cells) &&
         double(visible) >= params_.min_visible_fraction * double(f.cells.size());
}

std::vector<ViewpointPair> PairSampler::best(std::vector<ViewpointPair> pairs) const {
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const ViewpointPair& a, const ViewpointPair& b) { return a.score.h > b.score.h; });
  if (pairs.size() > static_cast<std::size_t>(params_.pairs_kept)) pairs.resize(params_.pairs_kept);
  return pairs;
}

void PairSampler::addCandidate(const FrontierGeometry& f, const Vec3& p, std::vector<Viewpoint>& candidates) const {
  if (!validPosition(p)) return;
  const Vec3 to = f.mean - p;
  const double centre_yaw = std::atan2(to.y(), to.x());
  for (double off : params_.yaw_offsets_deg) {
    Viewpoint vp{p, wrapAngle(centre_yaw + off * kDeg), {}};
    vp.visible = visibleCells(f, p, vp.yaw_rad);
    if (enoughCoverage(f, vp.visible.size())) candidates.push_back(std::move(vp));
  }
}

std::vector<Viewpoint> PairSampler::ringCandidates(const FrontierGeometry& f) const {
  std::vector<Viewpoint> candidates;
  const int angles = std::max(1, static_cast<int>(std::round(360.0 / params_.ring_step_deg)));
  for (int ri = 0; ri < params_.ring_count; ++ri) {
    const double r = params_.ring_count == 1
                         ? params_.ring_min_radius_m
                         : params_.ring_min_radius_m + (params_.ring_max_radius_m - params_.ring_min_radius_m) * ri /
                                                           (params_.ring_count - 1);
    for (int ai = 0; ai < angles; ++ai) {
      const double phi = -std::numbers::pi + 2.0 * std::numbers::pi * ai / angles;
      for (double dz : params_.height_offsets_m) addCandidate(f, f.mean + Vec3(r * std::cos(phi), r * std::sin(phi), dz), candidates);
    }
  }
  return candidates;
}

std::vector<Viewpoint> PairSampler::latticeCandidates(const FrontierGeometry& f) const {
  // World-aligned, so that the lattice's rows run along the axis-aligned walls of a corridor.
  std::vector<Viewpoint> candidates;
  const double step = params_.lattice_step_m, r_max = params_.ring_max_radius_m;
  const auto lo = [&](double c) { return static_cast<int>(std::ceil((c - r_max) / step)); };
  const auto hi = [&](double c) { return static_cast<int>(std::floor((c + r_max) / step)); };
  for (int i = lo(f.mean.x()); i <= hi(f.mean.x()); ++i) {
    for (int j = lo(f.mean.y()); j <= hi(f.mean.y()); ++j) {
      const double x = i * step, y = j * step;
      const double r = std::hypot(x - f.mean.x(), y - f.mean.y());
      if (r < params_.ring_min_radius_m || r > r_max) continue;
      for (double dz : params_.lattice_height_offsets_m) addCandidate(f, Vec3(x, y, f.mean.z() + dz), candidates);
    }
  }
  return candidates;
}

std::vector<ViewpointPair> PairSampler::pairCandidates(std::vector<Viewpoint> candidates, const FrontierGeometry& f) const {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Viewpoint& a, const Viewpoint& b) { return a.visible.size() > b.visible.size(); });
  if (candidates.size() > static_cast<std::size_t>(params_.max_candidates)) candidates.resize(params_.max_candidates);

  std::vector<ViewpointPair> pairs;
  if (params_.evaluation == PairEvaluation::kNone) {
    for (const Viewpoint& c : candidates) {
      ViewpointPair single{c, c, {}, SamplingMode::kUniform, true};
      single.score.overlap = 1.0;
      single.score.h = double(c.visible.size()) / double(std::max<std::size_t>(1, f.cells.size()));
      pairs.push_back(std::move(single));
    }
    return best(std::move(pairs));
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    for (std::size_t j = i + 1; j < candidates.size(); ++j) {
      const double baseline = (candidates[i].position - candidates[j].position).norm();
      if (baseline < params_.min_baseline_m || baseline > params_.max_baseline_m) continue;
      ViewpointPair pair{candidates[i], candidates[j], {}, SamplingMode::kUniform, false};
      pair.score = scorePair(pair.first, pair.second, f.mean, f.normal, params_.evaluation, params_.reconstructability);
      if (pair.score.h > 0.0) pairs.push_back(std::move(pair));
    }
  }
  return best(std::move(pairs));
}

std::vector<ViewpointPair> PairSampler::sampleUniform(const FrontierGeometry& f) const {
  return pairCandidates(ringCandidates(f), f);
}

std::vector<ViewpointPair> PairSampler::sampleLattice(const FrontierGeometry& f) const {
  if (f.cells.empty() || !latticeEnabled()) return {};
  return reconstructable(pairCandidates(latticeCandidates(f), f));
}

void PairSampler::addLinePairs(const std::vector<std::pair<double, Viewpoint>>& line, const FrontierGeometry& f,
                               std::vector<ViewpointPair>& pairs) const {
  for (std::size_t i = 0; i < line.size(); ++i) {
    for (std::size_t j = i + 1; j < line.size(); ++j) {
      const double baseline = std::abs(line[j].first - line[i].first);
      if (baseline < params_.min_baseline_m || baseline > params_.max_baseline_m) continue;
      ViewpointPair pair{line[i].second, line[j].second, {}, SamplingMode::kLine, false};
      pair.score = scorePair(pair.first, pair.second, f.mean, f.normal, params_.evaluation, params_.reconstructability);
      if (pair.score.h > 0.0) pairs.push_back(std::move(pair));
    }
  }
}

std::vector<ViewpointPair> PairSampler::sampleLine(const FrontierGeometry& f) const {
  // Lines need a horizontal normal: a frontier facing up or down has no "parallel" flight line.
  Vec3 n_h(f.normal.x(), f.normal.y(), 0.0);
  if (n_h.norm() < 0.3) return {};
  n_h.normalize();
  const Vec3 u = Vec3::UnitZ().cross(n_h);  // along the frontier, horizontal
  const double half_fov = 0.5 * camera_.horizontalFov() - params_.fov_margin_deg * kDeg;
  const double reach = f.extent_m + params_.line_extension_m;
  const int samples = static_cast<int>(std::floor(2.0 * reach / params_.line_step_m)) + 1;
  std::vector<ViewpointPair> pairs;
  for (double offset : params_.line_offsets_m) {
    for (double dz : params_.line_height_offsets_m) {
      const Vec3 origin = f.mean - n_h * offset + Vec3(0.0, 0.0, dz);  // the line passes here
      for (int sign : {+1, -1}) {  // the two flight directions along the line
        const Vec3 travel = double(sign) * u;
        const double travel_yaw = std::atan2(travel.y(), travel.x());
        // Viewpoints in flight order along the line.
        std::vector<std::pair<double, Viewpoint>> line;
        for (int k = 0; k < samples; ++k) {
          const double s = double(sign) * (-reach + k * params_.line_step_m);
          const Vec3 p = origin + u * s;
          const Vec3 to = f.mean - p;
          const double to_yaw = std::atan2(to.y(), to.x());
          const double between = angleDiff(to_yaw, travel_yaw);
          // Both the frontier and the flight direction in view: their angle fits in the FoV.
          if (std::abs(between) > 2.0 * half_fov) continue;
          if (!validPosition(p)) continue;
          const double turn = params_.line_yaw_towards_frontier ? std::clamp(between, -half_fov, half_fov) : 0.5 * between;
          Viewpoint vp{p, wrapAngle(travel_yaw + turn), {}};
          vp.visible = visibleCells(f, p, vp.yaw_rad);
          if (enoughCoverage(f, vp.visible.size())) line.emplace_back(s * sign, std::move(vp));
        }
        addLinePairs(line, f, pairs);
      }
    }
  }
  return best(std::move(pairs));
}

std::vector<ViewpointPair> PairSampler::sampleFallback(const FrontierGeometry& f) const {
  if (f.cells.empty() || !hasFallbacks()) return {};
  return reconstructable(sampleUniform(f));
}

std::vector<ViewpointPair> PairSampler::sample(const FrontierGeometry& f) const {
  if (f.cells.empty()) return {};
  std::vector<ViewpointPair> pairs;
  // Single viewpoints (the `none` ablation) are sampled like FUEL: uniformly.
  const bool lines = params_.evaluation != PairEvaluation::kNone &&
                     (params_.mode == SamplingMode::kLine || params_.mode == SamplingMode::kCombined);
  if (lines) pairs = sampleLine(f);
  const bool line_good = !pairs.empty() && pairs.front().score.h >= minScore(SamplingMode::kLine);
  if (params_.mode == SamplingMode::kUniform || params_.evaluation == PairEvaluation::kNone ||
      (params_.mode == SamplingMode::kCombined && !line_good)) {
    pairs = sampleUniform(f);
  }
  return reconstructable(std::move(pairs));
}

}  // namespace parallax::exploration
