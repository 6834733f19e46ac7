#include "core/exploration/reconstructability.h"

#include <algorithm>
#include <cmath>

namespace parallax::exploration {

void ReconstructabilityParams::visit(ParamVisitor& v) {
  v.value("k1", k1, ParamRange::positive());
  v.value("k3", k3, ParamRange::positive());
  v.value("alpha_min_rad", alpha_min_rad, ParamRange::between(0.0, std::numbers::pi / 2));
  v.value("alpha_max_rad", alpha_max_rad);
  v.value("d_max_m", d_max_m, ParamRange::positive());
}

void ReconstructabilityParams::validate() const {
  checkRange("alpha_max_rad", alpha_max_rad, alpha_min_rad, std::numbers::pi);
}

double w1(double alpha, const ReconstructabilityParams& p) {
  return 1.0 / (1.0 + std::exp(-p.k1 * (alpha - p.alpha_min_rad)));
}

double w3(double alpha, const ReconstructabilityParams& p) {
  return 1.0 - 1.0 / (1.0 + std::exp(-p.k3 * (alpha - p.alpha_max_rad)));
}

double w2(double d, const ReconstructabilityParams& p) { return 1.0 - std::min(1.0, d / p.d_max_m); }

double w4(double theta1, double theta2) { return std::min(std::abs(std::cos(theta1)), std::abs(std::cos(theta2))); }

double overlap(std::span<const std::uint16_t> a, std::span<const std::uint16_t> b) {
  std::size_t i = 0, j = 0, common = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] == b[j]) {
      ++common;
      ++i;
      ++j;
    } else if (a[i] < b[j]) {
      ++i;
    } else {
      ++j;
    }
  }
  const std::size_t uni = a.size() + b.size() - common;
  return uni == 0 ? 0.0 : double(common) / double(uni);
}

PairScore scorePair(const Viewpoint& v1, const Viewpoint& v2, const Vec3& target, const Vec3& normal,
                    PairEvaluation evaluation, const ReconstructabilityParams& p) {
  PairScore s;
  const Vec3 r1 = v1.position - target, r2 = v2.position - target;
  const double n1 = r1.norm(), n2 = r2.norm();
  s.alpha_rad = (n1 > 1e-9 && n2 > 1e-9) ? std::acos(std::clamp(r1.dot(r2) / (n1 * n2), -1.0, 1.0)) : 0.0;
  s.d_m = std::max(n1, n2);
  // Lines of sight from the viewpoints to the frontier against its normal.
  s.theta1_rad = n1 > 1e-9 ? std::acos(std::clamp((-r1 / n1).dot(normal), -1.0, 1.0)) : 0.0;
  s.theta2_rad = n2 > 1e-9 ? std::acos(std::clamp((-r2 / n2).dot(normal), -1.0, 1.0)) : 0.0;
  s.w1 = w1(s.alpha_rad, p);
  s.w2 = w2(s.d_m, p);
  s.w3 = w3(s.alpha_rad, p);
  s.w4 = w4(s.theta1_rad, s.theta2_rad);
  s.overlap = overlap(v1.visible, v2.visible);
  s.h = evaluation == PairEvaluation::kOverlap ? s.overlap : s.w1 * s.w2 * s.w3 * s.w4 * s.overlap;
  return s;
}

}  // namespace parallax::exploration
