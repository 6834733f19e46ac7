#pragma once
// Sampling and evaluation of viewpoint pairs for one frontier (paper, "Viewpoint Planning").
//
// uniform:  FUEL's cylindrical sampling around the frontier (rings of radii r_min..r_max at
//           the frontier's height and optional height offsets), with yaws sampled around the
//           direction towards the frontier's centre; pairs are all combinations.
// line:     viewpoints on lines parallel to the frontier, offset along its normal; each yaw
//           is the bisector of the line direction and the direction to the frontier, so both
//           stay in the field of view and the pair is flown without rotating on the spot.
// combined: line first, uniform when no line pair reaches `min_score` (the paper's choice).
// lattice:  our extension, for the frontiers the other modes leave without a pair (the
//           frontier structure's second pass, when exploration would otherwise end): the
//           candidates lie on a world-aligned horizontal lattice over the rings' annulus, at
//           more heights. The rings' rays 15 degrees apart miss a corridor's narrow free band,
//           and its width leaves no room for sideways parallax: the lattice finds the band and
//           its heights give vertical pairs.
//
// Every candidate is inside the box, clear of obstacles (ESDF), not next to unknown space,
// and sees at least `min_visible_fraction` of the frontier's downsampled cells (in the field
// of view, within range, with a free line of sight in the map).

#include <utility>
#include <vector>

#include "core/common/params.h"
#include "core/exploration/reconstructability.h"
#include "core/exploration/viewpoint_pair.h"
#include "core/geometry/camera_model.h"
#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"

namespace parallax::exploration {

struct PairSamplerParams {
  SamplingMode mode = SamplingMode::kCombined;   // paper: combined in all experiments
  PairEvaluation evaluation = PairEvaluation::kHeuristic;
  ReconstructabilityParams reconstructability;
  // uniform sampling (FUEL candidate_rmin/rmax/rnum/dphi)
  double ring_min_radius_m = 1.0;
  double ring_max_radius_m = 2.5;
  int ring_count = 4;
  double ring_step_deg = 15.0;
  std::vector<double> height_offsets_m = {0.0, 0.4};
  std::vector<double> yaw_offsets_deg = {-15.0, 0.0, 15.0};
  // lattice sampling (the second pass, in combined mode; 0 = off): horizontal spacing, and
  // heights relative to the frontier's centre
  double lattice_step_m = 0.25;
  std::vector<double> lattice_height_offsets_m = {-0.4, 0.0, 0.4, 0.8};
  // line sampling
  std::vector<double> line_offsets_m = {1.0, 1.5, 2.0, 2.5};
  double line_step_m = 0.3;
  double line_extension_m = 2.5;                 // beyond the frontier's extent on each side
  std::vector<double> line_height_offsets_m = {0.0};  // line heights relative to the frontier's centre
  // true: each line viewpoint's yaw as close to the frontier as keeping the flight direction in
  // view allows; false: the bisector of the two
  bool line_yaw_towards_frontier = false;
  double line_min_score = 0.02;                  // a line pair below it sends the frontier to uniform sampling
  double min_baseline_m = 0.3;
  double max_baseline_m = 2.5;
  // validity
  double clearance_m = 0.45;                     // ESDF distance to obstacles
  double unknown_clearance_m = 0.3;              // FUEL min_candidate_clearance 0.21; = the planner's unknown probe
  double min_height_m = 0.5;
  double ceiling_margin_m = 0.3;
  double max_range_m = 4.5;                      // FUEL perception max_dist = map ray length
  double fov_margin_deg = 5.0;
  double min_visible_fraction = 0.25;
  int min_visible_cells = 4;
  // selection
  double min_score = 0.02;                       // below: no usable pair (line -> uniform)
  int max_candidates = 60;                       // best-covering candidates paired in uniform mode
  int pairs_kept = 5;

  void visit(ParamVisitor& v);
  void validate() const;
};

/// What the sampler needs to know about a frontier.
struct FrontierGeometry {
  Vec3 mean = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();      // unit, pointing into unknown space
  Vec3 principal = Vec3::UnitY();   // unit, largest spread
  double extent_m = 0.0;            // half the spread along the principal axis
  std::vector<Vec3> cells;          // downsampled cell centres
};

class PairSampler {
 public:
  PairSampler(const map::OccupancyMap& map, const map::Esdf& esdf, const geometry::CameraIntrinsics& camera,
              double gimbal_pitch_down_rad, const PairSamplerParams& params);

  /// Best pairs first; empty when the frontier cannot be reconstructed from any pair.
  std::vector<ViewpointPair> sample(const FrontierGeometry& frontier) const;
  /// The combined mode's fallback once every line pair of a frontier proved unflyable: the
  /// uniform pairs (empty in the other modes, which have no fallback).
  std::vector<ViewpointPair> sampleFallback(const FrontierGeometry& frontier) const;
  /// The second pass: pairs from the lattice's candidates that reach `min_score` (empty when
  /// the lattice is off or the mode is not combined).
  std::vector<ViewpointPair> sampleLattice(const FrontierGeometry& frontier) const;

  /// Candidate validity and coverage, exposed for tests and the inspector.
  bool validPosition(const Vec3& p) const;
  std::vector<std::uint16_t> visibleCells(const FrontierGeometry& f, const Vec3& p, double yaw) const;
  const PairSamplerParams& params() const { return params_; }

 private:
  std::vector<ViewpointPair> sampleUniform(const FrontierGeometry& f) const;
  // The combined mode's extra samplings (the fallback, the lattice) apply: they serve pairs.
  bool hasFallbacks() const;
  bool latticeEnabled() const;
  // The pairs that reach `min_score`.
  std::vector<ViewpointPair> reconstructable(std::vector<ViewpointPair> pairs) const;
  // Appends the candidates at `p` (one per yaw offset around the direction to the frontier's
  // centre) that are valid and cover enough of the frontier.
  void addCandidate(const FrontierGeometry& f, const Vec3& p, std::vector<Viewpoint>& candidates) const;
  std::vector<Viewpoint> ringCandidates(const FrontierGeometry& f) const;
  std::vector<Viewpoint> latticeCandidates(const FrontierGeometry& f) const;
  // The best-covering candidates paired with each other (or kept single in `none` mode).
  std::vector<ViewpointPair> pairCandidates(std::vector<Viewpoint> candidates, const FrontierGeometry& f) const;
  std::vector<ViewpointPair> sampleLine(const FrontierGeometry& f) const;
  bool lineOfSight(const Vec3& from, const Vec3& to) const;
  double minScore(SamplingMode mode) const;
  /// Every pair of `line`'s viewpoints (distance along the line, viewpoint; in flight order)
  /// within the baseline limits, scored.
  void addLinePairs(const std::vector<std::pair<double, Viewpoint>>& line, const FrontierGeometry& f,
                    std::vector<ViewpointPair>& pairs) const;
  bool enoughCoverage(const FrontierGeometry& f, std::size_t visible) const;
  std::vector<ViewpointPair> best(std::vector<ViewpointPair> pairs) const;

  const map::OccupancyMap& map_;
  const map::Esdf& esdf_;
  geometry::PinholeCamera camera_;
  double gimbal_pitch_;
  PairSamplerParams params_;
};

}  // namespace parallax::exploration
