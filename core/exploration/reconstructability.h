#pragma once
// The paper's reconstructability heuristic for a viewpoint pair (Seliunina et al., eq. 1-3,
// inspired by Smith et al. 2018):
//
//   h(V1, V2, C1, C2) = w1(alpha) w2(d) w3(alpha) w4(theta1, theta2) |C1 n C2| / |C1 u C2|
//
//   w1(alpha) = 1 / (1 + exp(-k1 (alpha - alpha_min)))      triangulation needs parallax
//   w3(alpha) = 1 - 1 / (1 + exp(-k3 (alpha - alpha_max)))  stereo matching fails beyond
//   w2(d)     = 1 - min(1, d / d_max)                        close-up views are better
//   w4        = min(|cos theta1|, |cos theta2|)              no grazing observation angles
//
// with alpha the parallax between the two views of the frontier, d the larger viewing
// distance, theta_i the angle between view i's line of sight and the frontier normal, and
// C_i the frontier cells visible from view i.

#include <numbers>
#include <span>

#include "core/common/params.h"
#include "core/exploration/viewpoint_pair.h"

namespace parallax::exploration {

struct ReconstructabilityParams {
  double k1 = 32.0;                          // paper: slope of w1
  double k3 = 8.0;                           // paper: slope of w3
  double alpha_min_rad = std::numbers::pi / 8;  // paper: minimal parallax for triangulation
  double alpha_max_rad = std::numbers::pi / 3;  // paper: maximal parallax for matching
  double d_max_m = 3.5;                      // paper: maximal desired distance

  void visit(ParamVisitor& v);
  void validate() const;
};

double w1(double alpha, const ReconstructabilityParams& p);
double w2(double d, const ReconstructabilityParams& p);
double w3(double alpha, const ReconstructabilityParams& p);
double w4(double theta1, double theta2);
/// Jaccard index of two sorted index lists.
double overlap(std::span<const std::uint16_t> a, std::span<const std::uint16_t> b);

/// All factors for viewpoints at p1, p2 looking at a frontier with centre `target` and unit
/// normal `normal`; `h` is set according to `evaluation` (heuristic product, or the overlap
/// alone).
PairScore scorePair(const Viewpoint& v1, const Viewpoint& v2, const Vec3& target, const Vec3& normal,
                    PairEvaluation evaluation, const ReconstructabilityParams& params);

}  // namespace parallax::exploration
