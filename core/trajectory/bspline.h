#pragma once
// Uniform cubic B-spline in D dimensions, the trajectory representation of FUEL and of the
// paper's joint optimisation (D = 4: x, y, z and yaw ξ as flat outputs).
//
// With control points q_0 ... q_{N-1} and knot span Δt the curve is defined on [0, (N-3)Δt];
// on segment k, u = t/Δt - k in [0, 1]:
//   p(u) = 1/6 [ (1-u)^3, 3u^3 - 6u^2 + 4, -3u^3 + 3u^2 + 3u + 1, u^3 ] [q_k, q_k+1, q_k+2, q_k+3]^T
// Derivatives are B-splines of lower degree over the differences of control points:
//   v_i = (q_{i+1} - q_i)/Δt,  a_i = (q_{i+2} - 2q_{i+1} + q_i)/Δt^2,  j_i = (q_{i+3} - 3q_{i+2} + 3q_{i+1} - q_i)/Δt^3
// and by the convex hull property the curve's velocity and acceleration are bounded by those
// of the control-point differences, which is what the optimiser's feasibility terms use.

#include <Eigen/Core>

#include "core/common/pose.h"

namespace parallax::trajectory {

class UniformBspline {
 public:
  UniformBspline() = default;
  /// `control_points` is N x D with N >= 4; `knot_span_s` > 0. Throws std::invalid_argument.
  UniformBspline(Eigen::MatrixXd control_points, double knot_span_s);

  int dimension() const { return static_cast<int>(control_points_.cols()); }
  int size() const { return static_cast<int>(control_points_.rows()); }
  double knotSpan() const { return dt_; }
  double duration() const { return (size() - 3) * dt_; }
  const Eigen::MatrixXd& controlPoints() const { return control_points_; }

  /// The `derivative`-th derivative (0-3) at time t, clamped to [0, duration()].
  Eigen::VectorXd evaluate(double t, int derivative = 0) const;

 private:
  Eigen::MatrixXd control_points_;
  double dt_ = 1.0;
};

}  // namespace parallax::trajectory
