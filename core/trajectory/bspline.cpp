#include "core/trajectory/bspline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace parallax::trajectory {

UniformBspline::UniformBspline(Eigen::MatrixXd control_points, double knot_span_s)
    : control_points_(std::move(control_points)), dt_(knot_span_s) {
  if (control_points_.rows() < 4) throw std::invalid_argument("a cubic B-spline needs at least 4 control points");
  if (!(dt_ > 0.0) || !std::isfinite(dt_)) throw std::invalid_argument("B-spline knot span must be positive");
}

Eigen::VectorXd UniformBspline::evaluate(double t, int derivative) const {
  const int segments = size() - 3;
  const double s = std::clamp(t / dt_, 0.0, double(segments));
  const int k = std::min(static_cast<int>(std::floor(s)), segments - 1);
  const double u = s - k, u2 = u * u, u3 = u2 * u;
  Eigen::Vector4d b;
  switch (derivative) {
    case 0: b << (1 - u) * (1 - u) * (1 - u), 3 * u3 - 6 * u2 + 4, -3 * u3 + 3 * u2 + 3 * u + 1, u3; break;
    case 1: b << -3 * (1 - u) * (1 - u), 9 * u2 - 12 * u, -9 * u2 + 6 * u + 3, 3 * u2; b /= dt_; break;
    case 2: b << 6 * (1 - u), 18 * u - 12, -18 * u + 6, 6 * u; b /= dt_ * dt_; break;
    case 3: b << -6, 18, -18, 6; b /= dt_ * dt_ * dt_; break;
    default: throw std::invalid_argument("B-spline derivative must be 0..3");
  }
  b /= 6.0;
  return (b.transpose() * control_points_.middleRows(k, 4)).transpose();
}

}  // namespace parallax::trajectory
