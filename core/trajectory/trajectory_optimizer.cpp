#include "core/trajectory/trajectory_optimizer.h"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/common/stopwatch.h"

namespace parallax::trajectory {

void DynamicLimits::visit(ParamVisitor& v) {
  v.value("max_velocity_mps", max_velocity_mps, ParamRange::positive());
  v.value("max_vertical_velocity_mps", max_vertical_velocity_mps, ParamRange::positive());
  v.value("max_acceleration_mps2", max_acceleration_mps2, ParamRange::positive());
  v.value("max_yaw_rate_radps", max_yaw_rate_radps, ParamRange::positive());
}

void DynamicLimits::validate() const {}

void TrajectoryOptimizerParams::visit(ParamVisitor& v) {
  visitEnum<TrajectoryMode>(v, "mode", mode, kTrajectoryModeNames);
  visitGroup(v, "limits", limits);
  v.value("control_point_spacing_m", control_point_spacing_m, ParamRange::positive());
  v.value("dense_spacing_m", dense_spacing_m, ParamRange::positive());
  v.value("relaxed_face_motion_min_m", relaxed_face_motion_min_m, ParamRange::nonNegative());
  v.value("heading_lookahead_m", heading_lookahead_m, ParamRange::positive());
  v.value("planning_speed_fraction", planning_speed_fraction, ParamRange::between(0.05, 1.0));
  v.value("smoothness_position_weight", smoothness_position_weight, ParamRange::nonNegative());
  v.value("smoothness_yaw_weight", smoothness_yaw_weight, ParamRange::nonNegative());
  v.value("clearance_weight", clearance_weight, ParamRange::nonNegative());
  v.value("clearance_m", clearance_m, ParamRange::positive());
  v.value("feasibility_weight", feasibility_weight, ParamRange::nonNegative());
  v.value("fov_weight", fov_weight, ParamRange::nonNegative());
  v.value("fov_speed_scale_mps", fov_speed_scale_mps, ParamRange::positive());
  v.value("separation_weight", separation_weight, ParamRange::nonNegative());
  v.value("separation_m", separation_m, ParamRange::nonNegative());
  v.value("separation_window_s", separation_window_s, ParamRange::nonNegative());
  v.value("separation_window_step_s", separation_window_step_s, ParamRange::positive());
  v.value("yaw_waypoint_weight", yaw_waypoint_weight, ParamRange::nonNegative());
  v.value("look_ahead_s", look_ahead_s, ParamRange::positive());
  v.value("relax_time_s", relax_time_s, ParamRange::nonNegative());
  v.value("max_iterations", max_iterations, ParamRange::between(0, 100000));
  v.value("max_time_ms", max_time_ms, ParamRange::positive());
  v.value("lbfgs_memory", lbfgs_memory, ParamRange::between(0, 100000));
  visitGroup(v, "astar", astar);
}

void TrajectoryOptimizerParams::validate() const {
  validateGroup("limits", limits);
  validateGroup("astar", astar);
}

namespace {


constexpr int kFixed = 3;  // control points fixed at each end by the boundary conditions

// Runs L-BFGS over the inner control points in the dimensions `dims`. The best point seen is
// kept, because NLopt's time-limit and round-off returns still carry a usable result.
template <typename CostFn>
int minimise(Eigen::MatrixXd& q, const std::vector<int>& dims, const TrajectoryOptimizerParams& params, CostFn&& cost) {
  const int n_inner = static_cast<int>(q.rows()) - 2 * kFixed;
  if (n_inner <= 0 || params.max_iterations == 0) return 0;
  const int n = n_inner * static_cast<int>(dims.size());
  auto unpack = [&](const double* x, Eigen::MatrixXd& out) {
    for (int i = 0; i < n_inner; ++i)
      for (std::size_t d = 0; d < dims.size(); ++d) out(kFixed + i, dims[d]) = x[i * dims.size() + d];
  };
  std::vector<double> x(n);
  for (int i = 0; i < n_inner; ++i)
    for (std::size_t d = 0; d < dims.size(); ++d) x[i * dims.size() + d] = q(kFixed + i, dims[d]);

  struct Context {
    Eigen::MatrixXd work, grad;
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> best_x;
    int evaluations = 0;
  } ctx{q, Eigen::MatrixXd::Zero(q.rows(), q.cols()), std::numeric_limits<double>::infinity(), x, 0};

  auto objective = [&](unsigned, const double* xv, double* g) -> double {
    unpack(xv, ctx.work);
    ctx.grad.setZero();
    const double c = cost(ctx.work, g ? &ctx.grad : nullptr);
    ++ctx.evaluations;
    if (g) {
      for (int i = 0; i < n_inner; ++i)
        for (std::size_t d = 0; d < dims.size(); ++d) g[i * dims.size() + d] = ctx.grad(kFixed + i, dims[d]);
    }
    if (c < ctx.best) {
      ctx.best = c;
      ctx.best_x.assign(xv, xv + n);
    }
    return c;
  };
  using Objective = decltype(objective);
  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(n));
  opt.set_min_objective(
      [](unsigned nn, const double* xv, double* g, void* data) -> double { return (*static_cast<Objective*>(data))(nn, xv, g); },
      &objective);
  opt.set_maxeval(params.max_iterations);
  opt.set_maxtime(params.max_time_ms * 1e-3);
  // NLopt's default keeps as many correction pairs as evaluations (its memory heuristic),
  // which made an iteration cost O(k n): 85 % of the optimisation's time was L-BFGS's own
  // vector products, not the cost function.
  if (params.lbfgs_memory > 0) opt.set_vector_storage(static_cast<unsigned>(params.lbfgs_memory));
  opt.set_xtol_rel(1e-5);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // nlopt::roundoff_limited, forced stops: the best point seen below is still valid.
  }
  unpack(ctx.best_x.data(), q);
  return ctx.evaluations;
}

// Adds dc/dv for the velocity control point between rows i and i + 1.
void addVelocityGradient(Eigen::MatrixXd& g, int i, int dim, double dc_dv, double dt) {
  g(i + 1, dim) += dc_dv / dt;
  g(i, dim) -= dc_dv / dt;
}

double horizontalLength(const std::vector<PoseWaypoint>& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += (path[k].position - path[k - 1].position).head<2>().norm();
  return length;
}

// Turn, fly facing the motion, turn: the waypoints' yaw becomes the heading towards the path
// point `lookahead_m` ahead (the lattice path zigzags in 45-degree steps; the heading over a
// stretch of it does not), with a rotation in place at the start and, unless any arrival yaw
// will do, at the goal.
std::vector<PoseWaypoint> facingTheMotion(const std::vector<PoseWaypoint>& path, double lookahead_m, bool keep_arrival_yaw) {
  if (path.size() < 2) return path;
  std::vector<double> heading(path.size(), path.front().yaw_rad);
  double last = path.front().yaw_rad;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    std::size_t j = k + 1;
    while (j + 1 < path.size() && (path[j].position - path[k].position).head<2>().norm() < lookahead_m) ++j;
    const Vec3 d = path[j].position - path[k].position;
    if (d.head<2>().norm() > 1e-6) last = std::atan2(d.y(), d.x());  // a vertical stretch keeps the last heading
    heading[k] = last;
  }
  heading.back() = last;
  std::vector<PoseWaypoint> out{path.front(), {path.front().position, heading.front()}};
  for (std::size_t k = 1; k < path.size(); ++k) out.push_back({path[k].position, heading[k]});
  if (keep_arrival_yaw) out.push_back(path.back());
  return out;
}

}  // namespace

TrajectoryOptimizer::TrajectoryOptimizer(const map::OccupancyMap& map, const map::Esdf& esdf,
                                         const TrajectoryOptimizerParams& params,
                                         std::shared_ptr<const FreeSpaceCostToGo> shared_cost_to_go, const SurfaceMargin* margin)
    : map_(map), esdf_(esdf), margin_(margin), params_(params), astar_(map, esdf, params.astar, std::move(shared_cost_to_go), margin) {
  validateParams(params_);
}

UniformBspline TrajectoryOptimizer::initialise(const StartState& start, const std::vector<PoseWaypoint>& path,
                                               double spacing_m) const {
  const auto& lim = params_.limits;
  const double f = params_.planning_speed_fraction;
  // Unwrapped 4-D polyline from the start state.
  std::vector<Eigen::Vector4d> pts;
  pts.emplace_back(start.position.x(), start.position.y(), start.position.z(), start.yaw_rad);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double yaw = pts.back()(3) + angleDiff(path[k].yaw_rad, wrapAngle(pts.back()(3)));
    pts.emplace_back(path[k].position.x(), path[k].position.y(), path[k].position.z(), yaw);
  }
  if (pts.size() == 1) pts.push_back(pts.front());
  // Time allocation: each segment at a share of the limits (translation or rotation, whichever is slower).
  std::vector<double> times{0.0};
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const Eigen::Vector4d d = pts[k] - pts[k - 1];
    const double tau = std::max({d.head<2>().norm() / (f * lim.max_velocity_mps), std::abs(d(2)) / (f * lim.max_vertical_velocity_mps),
                                 std::abs(d(3)) / (f * lim.max_yaw_rate_radps)});
    times.push_back(times.back() + tau);
  }
  const double nominal_dt = (spacing_m > 0.0 ? spacing_m : params_.control_point_spacing_m) / (f * lim.max_velocity_mps);
  const double total = std::max(times.back(), 2.0 * nominal_dt);
  const int n = std::max(2, static_cast<int>(std::ceil(total / nominal_dt)));
  const double dt = total / n;
  auto sampleAt = [&](double t) -> Eigen::Vector4d {
    if (t >= times.back()) return pts.back();
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    const std::size_t k = static_cast<std::size_t>(it - times.begin());  // times[k-1] <= t < times[k]
    const double span = times[k] - times[k - 1];
    const double s = span > 0.0 ? (t - times[k - 1]) / span : 1.0;
    return pts[k - 1] + s * (pts[k] - pts[k - 1]);
  };
  Eigen::MatrixXd q(n + 5, 4);
  const Eigen::Vector4d p0 = pts.front();
  const Eigen::Vector4d v0(start.velocity.x(), start.velocity.y(), start.velocity.z(), start.yaw_rate_radps);
  // p(0) = (q0 + 4q1 + q2)/6 = p0, v(0) = (q2 - q0)/(2dt) = v0, a(0) = (q0 - 2q1 + q2)/dt^2 = 0.
  q.row(0) = (p0 - v0 * dt).transpose();
  q.row(1) = p0.transpose();
  q.row(2) = (p0 + v0 * dt).transpose();
  for (int k = 1; k <= n - 1; ++k) q.row(2 + k) = sampleAt(k * dt).transpose();
  for (int r = n + 2; r <= n + 4; ++r) q.row(r) = pts.back().transpose();  // at rest at the goal
  return UniformBspline(q, dt);
}

double TrajectoryOptimizer::cost(const Eigen::MatrixXd& q, double dt, bool position, bool yaw, bool fov,
                                 Eigen::MatrixXd* g, const SeparationTerm& separation) const {
  const auto& P = params_;
  const auto& lim = P.limits;
  const int N = static_cast<int>(q.rows());
  double c = 0.0;
  static constexpr double kJerkStencil[4] = {-1.0, 3.0, -3.0, 1.0};
  // Smoothness: third differences, normalised by the control-point spacing (position) and by
  // the yaw step the rate limit allows in one knot span (yaw).
  const double yaw_step = lim.max_yaw_rate_radps * dt;
  for (int i = 0; i + 3 < N; ++i) {
    const Eigen::Vector4d jd = (q.row(i + 3) - 3.0 * q.row(i + 2) + 3.0 * q.row(i + 1) - q.row(i)).transpose();
    if (position) {
      const double s2 = P.control_point_spacing_m * P.control_point_spacing_m;
      c += P.smoothness_position_weight * jd.head<3>().squaredNorm() / s2;
      if (g) for (int m = 0; m < 4; ++m) g->row(i + m).head<3>() += 2.0 * P.smoothness_position_weight * kJerkStencil[m] * jd.head<3>().transpose() / s2;
    }
    if (yaw) {
      const double s2 = yaw_step * yaw_step;
      c += P.smoothness_yaw_weight * jd(3) * jd(3) / s2;
      if (g) for (int m = 0; m < 4; ++m) (*g)(i + m, 3) += 2.0 * P.smoothness_yaw_weight * kJerkStencil[m] * jd(3) / s2;
    }
  }
  // ESDF clearance on the free control points.
  if (position) {
    for (int i = kFixed; i < N - kFixed; ++i) {
      // The nearer of the ESDF obstacles and the exploration box's walls.
      Vec3 grad, boundary_grad;
      const Vec3 p = q.row(i).head<3>().transpose();
      double d = esdf_.distanceAndGradient(p, grad);
      // The surface's pose-error margin moves it nearer; its own gradient is left out (it is
      // flat over a surface mapped at one time).
      if (margin_ && d < P.clearance_m + margin_->maximum()) {
        const double gn = grad.norm();
        d -= margin_->at(gn > 1e-9 ? Vec3(p - grad * (d / gn)) : p);
      }
      const double b = map_.boundaryDistance(p, &boundary_grad);
      if (b < d) {
        d = b;
        grad = boundary_grad;
      }
      if (d >= P.clearance_m) continue;
      const double e = P.clearance_m - d;
      c += P.clearance_weight * e * e;
      if (g) g->row(i).head<3>() -= 2.0 * P.clearance_weight * e * grad.transpose();
    }
  }
  // Separation from the other drones at the control point's time.
  if (position && separation.neighbours) {
    for (int i = kFixed; i < N - kFixed; ++i) {
      const Vec3 p = q.row(i).head<3>().transpose();
      // The other's positions over a window around the control point's time: time scaling
      // after the optimisation and tracking lag shift the meeting by a few seconds.
      const int half = static_cast<int>(P.separation_window_s / P.separation_window_step_s);
      for (int w = -half; w <= half; ++w) {
        const TimePoint t = separation.t0 + fromSeconds((i - 1) * dt + w * P.separation_window_step_s);
        for (const PredictedPath& other : *separation.neighbours) {
          const Vec3 d = p - other.positionAt(t);
          const double r = d.norm();
          if (r >= P.separation_m || r < 1e-9) continue;
          const double e = P.separation_m - r;
          c += P.separation_weight * e * e;
          if (g) g->row(i).head<3>() -= 2.0 * P.separation_weight * e * (d / r).transpose();
        }
      }
    }
  }
  // Feasibility on velocity and acceleration control points, and the limited-FoV term.
  for (int i = 0; i + 1 < N; ++i) {
    const Eigen::Vector4d v = (q.row(i + 1) - q.row(i)).transpose() / dt;
    if (position) {
      const double s = v.head<2>().norm();
      if (s > lim.max_velocity_mps) {
        const double e = s - lim.max_velocity_mps;
        c += P.feasibility_weight * e * e;
        if (g) for (int d = 0; d < 2; ++d) addVelocityGradient(*g, i, d, 2.0 * P.feasibility_weight * e * v(d) / s, dt);
      }
      const double ez = std::abs(v(2)) - lim.max_vertical_velocity_mps;
      if (ez > 0.0) {
        c += P.feasibility_weight * ez * ez;
        if (g) addVelocityGradient(*g, i, 2, 2.0 * P.feasibility_weight * ez * (v(2) > 0 ? 1.0 : -1.0), dt);
      }
    }
    if (yaw) {
      const double ey = std::abs(v(3)) - lim.max_yaw_rate_radps;
      if (ey > 0.0) {
        c += P.feasibility_weight * ey * ey;
        if (g) addVelocityGradient(*g, i, 3, 2.0 * P.feasibility_weight * ey * (v(3) > 0 ? 1.0 : -1.0), dt);
      }
    }
    if (fov) {
      // c = λ g(s) e², g = s²/(s² + s0²), e = wrap(ξ̄ - atan2(vy, vx)).
      const double s0 = P.fov_speed_scale_mps;
      const double s2 = v(0) * v(0) + v(1) * v(1);
      const double den = s2 + s0 * s0;
      const double gs = s2 / den;
      const double heading = std::atan2(v(1), v(0));
      const double e = wrapAngle(0.5 * (q(i, 3) + q(i + 1, 3)) - heading);
      c += P.fov_weight * gs * e * e;
      if (g) {
        const double dpsi = P.fov_weight * gs * e;  // d/dξ_i and d/dξ_{i+1} (ξ̄ = mean)
        (*g)(i, 3) += dpsi;
        (*g)(i + 1, 3) += dpsi;
        const double ddg = P.fov_weight * e * e * 2.0 * s0 * s0 / (den * den);
        const double dvx = 2.0 * P.fov_weight * e * v(1) / den + ddg * v(0);
        const double dvy = -2.0 * P.fov_weight * e * v(0) / den + ddg * v(1);
        addVelocityGradient(*g, i, 0, dvx, dt);
        addVelocityGradient(*g, i, 1, dvy, dt);
      }
    }
  }
  if (position) {
    for (int i = 0; i + 2 < N; ++i) {
      const Vec3 a = (q.row(i + 2) - 2.0 * q.row(i + 1) + q.row(i)).head<3>().transpose() / (dt * dt);
      const double s = a.norm();
      if (s <= lim.max_acceleration_mps2) continue;
      const double e = s - lim.max_acceleration_mps2;
      c += P.feasibility_weight * e * e;
      if (g) {
        const Vec3 da = 2.0 * P.feasibility_weight * e * a / s / (dt * dt);
        g->row(i).head<3>() += da.transpose();
        g->row(i + 1).head<3>() -= 2.0 * da.transpose();
        g->row(i + 2).head<3>() += da.transpose();
      }
    }
  }
  return c;
}

double TrajectoryOptimizer::yawWaypointCost(const Eigen::MatrixXd& q, const std::vector<double>& targets,
                                            Eigen::MatrixXd* g) const {
  // ξ((i-1)Δt) = (q_{i-1} + 4q_i + q_{i+1})/6 against the look-forward heading.
  double c = 0.0;
  const double w = params_.yaw_waypoint_weight;
  for (int i = 1; i + 1 < static_cast<int>(q.rows()); ++i) {
    if (std::isnan(targets[i])) continue;
    const double e = (q(i - 1, 3) + 4.0 * q(i, 3) + q(i + 1, 3)) / 6.0 - targets[i];
    c += w * e * e;
    if (g) {
      (*g)(i - 1, 3) += 2.0 * w * e / 6.0;
      (*g)(i, 3) += 2.0 * w * e * 4.0 / 6.0;
      (*g)(i + 1, 3) += 2.0 * w * e / 6.0;
    }
  }
  return c;
}

int TrajectoryOptimizer::optimise(Eigen::MatrixXd& q, double dt, bool joint, const SeparationTerm& separation) const {
  const std::vector<int> dims = joint ? std::vector<int>{0, 1, 2, 3} : std::vector<int>{0, 1, 2};
  return minimise(q, dims, params_,
                  [&](const Eigen::MatrixXd& x, Eigen::MatrixXd* g) { return cost(x, dt, true, joint, joint, g, separation); });
}

int TrajectoryOptimizer::optimiseYawSeparately(Eigen::MatrixXd& q, double dt) const {
  const int N = static_cast<int>(q.rows());
  // FUEL's initial yaw: from the start yaw straight to the goal yaw.
  const double y0 = q(kFixed - 1, 3), y1 = q(N - kFixed, 3);
  for (int i = kFixed; i < N - kFixed; ++i) q(i, 3) = y0 + (y1 - y0) * double(i - kFixed + 1) / double(N - 2 * kFixed + 1);
  const UniformBspline position(q, dt);
  const double T = position.duration();
  std::vector<double> targets(N, std::numeric_limits<double>::quiet_NaN());
  for (int i = kFixed; i < N - kFixed; ++i) {
    const double t = (i - 1) * dt;
    if (t > T - params_.relax_time_s) continue;
    const Eigen::Vector2d ahead = (position.evaluate(std::min(T, t + params_.look_ahead_s)) - position.evaluate(t)).head<2>();
    if (ahead.norm() < 0.1) continue;  // hardly moving: no heading to look along
    const double heading = std::atan2(ahead.y(), ahead.x());
    targets[i] = q(i, 3) + angleDiff(heading, wrapAngle(q(i, 3)));
  }
  return minimise(q, {3}, params_, [&](const Eigen::MatrixXd& x, Eigen::MatrixXd* g) {
    return cost(x, dt, false, true, false, g) + yawWaypointCost(x, targets, g);
  });
}

double TrajectoryOptimizer::feasibleKnotSpan(const Eigen::MatrixXd& q, double dt) const {
  const auto& lim = params_.limits;
  double ratio = 1.0;
  for (int i = 0; i + 1 < q.rows(); ++i) {
    const Eigen::Vector4d v = (q.row(i + 1) - q.row(i)).transpose() / dt;
    ratio = std::max({ratio, v.head<2>().norm() / lim.max_velocity_mps, std::abs(v(2)) / lim.max_vertical_velocity_mps,
                      std::abs(v(3)) / lim.max_yaw_rate_radps});
  }
  for (int i = 0; i + 2 < q.rows(); ++i) {
    const Vec3 a = (q.row(i + 2) - 2.0 * q.row(i + 1) + q.row(i)).head<3>().transpose() / (dt * dt);
    ratio = std::max(ratio, std::sqrt(a.norm() / lim.max_acceleration_mps2));
  }
  return dt * ratio;
}

TrajectoryPlan TrajectoryOptimizer::plan(TimePoint t0, const StartState& start, const PoseWaypoint& goal,
                                         const PlanOptions& options) const {
  TrajectoryPlan out;
  const auto t_search = SteadyClock::now();
  const PoseWaypoint from{start.position, start.yaw_rad};
  YawPath path;
  const TrajectoryMode search_mode =
      options.relax_heading && params_.mode == TrajectoryMode::kAStar ? TrajectoryMode::kBaseline : params_.mode;
  switch (search_mode) {
    case TrajectoryMode::kAStar: {
      // A goal whose in-view approach is closed in costs no search at all; then the position
      // search: an unreachable goal is found out 32 yaw bins cheaper.
      const double tolerance = options.free_goal_yaw ? std::numbers::pi : -1.0;
      if (astar_.approachProvenBlocked(from, goal, tolerance)) {
        path.status = SearchStatus::kNoPath;
        break;
      }
      path = astar_.searchPosition(from, goal, options.max_expansions);
      const int spent = path.expansions;
      if (path.status == SearchStatus::kFound) {
        // A budget the position search used up leaves the yaw search none: report the limit.
        const int left = options.max_expansions > 0 ? options.max_expansions - spent : 0;
        if (options.max_expansions > 0 && left <= 0) {
          path = YawPath{};
          path.status = SearchStatus::kExpansionLimit;
        } else {
          path = astar_.search(from, goal, tolerance, left);
        }
        path.expansions += spent;
      }
      break;
    }
    case TrajectoryMode::kBaseline: path = astar_.searchPosition(from, goal, options.max_expansions); break;
    case TrajectoryMode::kConstrained:
      path.status = SearchStatus::kFound;
      path.waypoints = {from, goal};
      break;
  }
  out.timing.search_ms = msSince(t_search);
  out.expansions = path.expansions;
  switch (path.status) {
    case SearchStatus::kFound: break;
    case SearchStatus::kStartInCollision: out.status = PlanStatus::kStartBlocked; out.detail = "start not traversable"; return out;
    case SearchStatus::kGoalInCollision:
      out.status = PlanStatus::kGoalBlocked;
      out.detail = "goal not traversable: " + astar_.whyNotTraversable(goal.position);
      return out;
    case SearchStatus::kNoPath: out.status = PlanStatus::kNoPath; out.detail = "no path"; return out;
    case SearchStatus::kExpansionLimit: out.status = PlanStatus::kNoPath; out.detail = "search expansion limit"; return out;
  }
  if (options.free_goal_yaw && search_mode != TrajectoryMode::kAStar && path.waypoints.size() >= 2) {
    const Vec3 d = path.waypoints.back().position - path.waypoints[path.waypoints.size() - 2].position;
    if (d.head<2>().norm() > 1e-6) path.waypoints.back().yaw_rad = std::atan2(d.y(), d.x());
  }
  if (options.relax_heading && params_.mode != TrajectoryMode::kBaseline &&
      horizontalLength(path.waypoints) >= params_.relaxed_face_motion_min_m) {
    path.waypoints = facingTheMotion(path.waypoints, params_.heading_lookahead_m, !options.free_goal_yaw);
  }
  out.initial_path = path.waypoints;
  const auto t_opt = SteadyClock::now();
  const UniformBspline init = initialise(start, path.waypoints, options.follow_search_path ? params_.dense_spacing_m : 0.0);
  Eigen::MatrixXd q = init.controlPoints();
  out.unoptimised = unoptimised(t0, init);
  if (options.follow_search_path) {
    out.trajectory = out.unoptimised;
    out.timing.optimise_ms = msSince(t_opt);
    out.status = PlanStatus::kOk;
    return out;
  }
  const SeparationTerm separation{t0, options.neighbours};
  double dt = init.knotSpan();
  // With other drones the timing matters: when time scaling stretches the result, the
  // separation held at the old control-point times only, so it is optimised again at the new.
  const int rounds = options.neighbours && !options.neighbours->empty() ? 3 : 1;
  for (int round = 0; round < rounds; ++round) {
    if (params_.mode == TrajectoryMode::kBaseline) {
      out.iterations += optimise(q, dt, false, separation);
      out.iterations += optimiseYawSeparately(q, dt);
    } else {
      out.iterations += optimise(q, dt, true, separation);
    }
    const double stretched = feasibleKnotSpan(q, dt);
    if (stretched <= dt * 1.001) break;
    dt = stretched;
  }
  out.cost = cost(q, dt, true, true, params_.mode != TrajectoryMode::kBaseline, nullptr, separation);
  out.trajectory = Trajectory(t0, UniformBspline(q, feasibleKnotSpan(q, dt)));
  out.timing.optimise_ms = msSince(t_opt);
  out.status = PlanStatus::kOk;
  return out;
}

Trajectory TrajectoryOptimizer::unoptimised(TimePoint t0, const UniformBspline& init) const {
  const Eigen::MatrixXd& q = init.controlPoints();
  return Trajectory(t0, UniformBspline(q, feasibleKnotSpan(q, init.knotSpan())));
}

TrajectoryPlan TrajectoryOptimizer::straight(TimePoint t0, const StartState& start, const PoseWaypoint& goal) const {
  TrajectoryPlan out;
  out.initial_path = {PoseWaypoint{start.position, start.yaw_rad}, PoseWaypoint{goal.position, start.yaw_rad}};
  out.unoptimised = unoptimised(t0, initialise(start, out.initial_path, params_.dense_spacing_m));
  out.trajectory = out.unoptimised;
  out.status = PlanStatus::kOk;
  return out;
}

}  // namespace parallax::trajectory
