#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numbers>

#include "core/trajectory/trajectory_check.h"
#include "core/trajectory/trajectory_optimizer.h"
#include "core/trajectory/yaw_aware_astar.h"
#include "tests/support/test_maps.h"

namespace parallax::trajectory {
namespace {

TrajectoryOptimizerParams paramsFor(TrajectoryMode mode) {
  TrajectoryOptimizerParams p;
  p.mode = mode;
  p.max_time_ms = 1000.0;  // deterministic: iteration-limited, not time-limited, in tests
  p.astar.max_expansions = 1000000;  // the 6 m detour through the gap in a 3 m tall room
  return p;
}

TEST(UniformBsplineTest, DerivativesMatchFiniteDifferences) {
  Eigen::MatrixXd q(6, 2);
  q << 0, 0, 1, 2, 3, 1, 4, 4, 6, 2, 7, 7;
  const UniformBspline s(q, 0.5);
  EXPECT_DOUBLE_EQ(s.duration(), 1.5);
  for (double t : {0.1, 0.6, 1.2}) {
    const double h = 1e-5;
    for (int d = 0; d < 3; ++d) {
      const Eigen::VectorXd fd = (s.evaluate(t + h, d) - s.evaluate(t - h, d)) / (2 * h);
      EXPECT_LT((fd - s.evaluate(t, d + 1)).norm(), 1e-4) << "derivative " << d + 1 << " at " << t;
    }
  }
  EXPECT_THROW(UniformBspline(Eigen::MatrixXd::Zero(3, 2), 0.1), std::invalid_argument);
}

TEST(TrajectoryTest, StatsMeasureLengthAndUnwrappedRotation) {
  // Control points on a straight 2 m line (three repeated at each end: at rest there) while
  // the yaw makes one and a half turns: the
  // rotation is counted in full, not wrapped to the net change.
  const int n = 12;
  Eigen::MatrixXd q(n, 4);
  for (int i = 0; i < n; ++i) q.row(i) << 2.0 * std::clamp(i - 2, 0, n - 5) / (n - 5), 0.0, 1.0, 3.0 * std::numbers::pi * std::clamp(i - 2, 0, n - 5) / (n - 5);
  const Trajectory t(TimePoint{}, UniformBspline(q, 0.5));
  const TrajectoryStats s = t.stats();
  EXPECT_NEAR(s.duration_s, t.duration(), 1e-12);
  EXPECT_NEAR(s.length_m, 2.0, 0.02);
  EXPECT_NEAR(s.yaw_travel_rad, 3.0 * std::numbers::pi, 0.05);
}

TEST(TrajectoryTest, ATranslatedTrajectoryIsTheSameMotionMoved) {
  Eigen::MatrixXd q(6, 4);
  q << 0, 0, 1, 0.0, 1, 0, 1, 0.3, 2, 1, 1, 0.6, 3, 1, 2, 0.9, 4, 2, 2, 1.2, 5, 2, 2, 1.5;
  const Trajectory t(TimePoint{} + fromSeconds(3.0), UniformBspline(q, 0.5));
  const Vec3 d(0.2, -0.1, 0.05);
  const Trajectory moved = t.translated(d);
  EXPECT_EQ(moved.start(), t.start());
  EXPECT_DOUBLE_EQ(moved.duration(), t.duration());
  for (const double s : {0.0, 0.4, 1.1, t.duration()}) {
    EXPECT_LT((moved.at(s).position - t.at(s).position - d).norm(), 1e-12);
    EXPECT_LT((moved.at(s).velocity - t.at(s).velocity).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(moved.at(s).yaw_rad, t.at(s).yaw_rad);
  }
  EXPECT_TRUE(Trajectory().translated(d).empty());
}

TEST(TrajectoryOptimizerTest, InitialisationHoldsTheBoundaryConditions) {
  test::KnownRoom room(false);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kAStar));
  StartState start{Vec3(1, 3, 1.5), Vec3(0.4, -0.2, 0.1), 0.3, 0.2};
  const UniformBspline s = opt.initialise(start, {{start.position, 0.3}, {Vec3(3, 3, 1.5), 0.0}, {Vec3(4, 2, 1.2), -2.9}});
  const Trajectory t(TimePoint{}, s);
  EXPECT_LT((t.at(0.0).position - start.position).norm(), 1e-9);
  EXPECT_LT((t.at(0.0).velocity - start.velocity).norm(), 1e-9);
  EXPECT_NEAR(t.at(0.0).yaw_rad, 0.3, 1e-9);
  EXPECT_NEAR(t.at(0.0).yaw_rate_radps, 0.2, 1e-9);
  const TrajectoryState end = t.at(t.duration());
  EXPECT_LT((end.position - Vec3(4, 2, 1.2)).norm(), 1e-9);
  EXPECT_NEAR(angleDiff(end.yaw_rad, -2.9), 0.0, 1e-9);
  // Unwrapped: 0.0 -> -2.9 turns clockwise by 2.9 rad, not counter-clockwise through +pi.
  EXPECT_LT(s.controlPoints()(s.size() - 1, 3), 0.0);
}

TEST(TrajectoryOptimizerTest, CostGradientMatchesFiniteDifferences) {
  test::KnownRoom room(true);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kAStar));
  const UniformBspline s = opt.initialise({Vec3(4.2, 2, 1.5), Vec3(0.5, 0.5, 0), 0.0, 0.0},
                                          {{Vec3(4.2, 2, 1.5), 0.0}, {Vec3(4.4, 5.0, 1.0), 2.0}});
  Eigen::MatrixXd q = s.controlPoints();
  q(4, 3) += 0.7;  // yaw off the heading: the FoV term is active
  q(5, 0) += 0.4;  // towards the wall: the clearance term is active
  Eigen::MatrixXd grad = Eigen::MatrixXd::Zero(q.rows(), q.cols());
  opt.cost(q, s.knotSpan(), true, true, true, &grad);
  const double h = 1e-6;
  for (int i = 3; i < q.rows() - 3; ++i)
    for (int d = 0; d < 4; ++d) {
      Eigen::MatrixXd a = q, b = q;
      a(i, d) += h;
      b(i, d) -= h;
      const double fd = (opt.cost(a, s.knotSpan(), true, true, true, nullptr) - opt.cost(b, s.knotSpan(), true, true, true, nullptr)) / (2 * h);
      EXPECT_NEAR(grad(i, d), fd, 1e-3 * std::max(1.0, std::abs(fd))) << "control point " << i << " dim " << d;
    }
}

TEST(TrajectoryOptimizerTest, SeparationGradientMatchesFiniteDifferences) {
  test::KnownRoom room(false);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kAStar));
  const UniformBspline s = opt.initialise({Vec3(2, 2, 1.5), Vec3::Zero(), 0.0, 0.0}, {{Vec3(2, 2, 1.5), 0.0}, {Vec3(6, 2, 1.5), 0.0}});
  const Eigen::MatrixXd q = s.controlPoints();
  // Another drone hovering beside the middle of the path: the separation term is active.
  const PredictedPaths others{{.uav = 1, .trajectory = {}, .rest_position = Vec3(4.0, 2.6, 1.5)}};
  const SeparationTerm sep{TimePoint{}, &others};
  Eigen::MatrixXd grad = Eigen::MatrixXd::Zero(q.rows(), q.cols());
  const double with = opt.cost(q, s.knotSpan(), true, true, true, &grad, sep);
  EXPECT_GT(with, opt.cost(q, s.knotSpan(), true, true, true, nullptr));
  const double h = 1e-6;
  for (int i = 3; i < q.rows() - 3; ++i)
    for (int d = 0; d < 3; ++d) {
      Eigen::MatrixXd a = q, b = q;
      a(i, d) += h;
      b(i, d) -= h;
      const double fd = (opt.cost(a, s.knotSpan(), true, true, true, nullptr, sep) - opt.cost(b, s.knotSpan(), true, true, true, nullptr, sep)) / (2 * h);
      EXPECT_NEAR(grad(i, d), fd, 1e-3 * std::max(1.0, std::abs(fd))) << "control point " << i << " dim " << d;
    }
}

TEST(TrajectoryOptimizerTest, TwoDronesOnCrossingPathsKeepTheirSeparation) {
  test::KnownRoom room(false);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kAStar));
  // Drone 1 flies its diagonal first; drone 0 then plans the other diagonal over the same
  // seconds: without the other's path the two would meet in the middle of the room.
  const TrajectoryPlan first = opt.plan(TimePoint{}, StartState{Vec3(2, 5, 1.5), Vec3::Zero(), -0.6, 0.0}, {Vec3(8, 1, 1.5), -0.6});
  ASSERT_EQ(first.status, PlanStatus::kOk) << first.detail;
  const PredictedPaths others{{.uav = 1, .trajectory = first.trajectory, .rest_position = Vec3(2, 5, 1.5)}};
  const StartState start{Vec3(2, 1, 1.5), Vec3::Zero(), 0.6, 0.0};
  const PoseWaypoint goal{Vec3(8, 5, 1.5), 0.6};
  CheckScope scope;
  scope.neighbours = &others;
  const TrajectoryCheckParams check_params;
  const TrajectoryPlan blind = opt.plan(TimePoint{}, start, goal);
  ASSERT_EQ(blind.status, PlanStatus::kOk) << blind.detail;
  const TrajectoryCheck blind_check = checkTrajectory(blind.trajectory, room.map, *room.esdf, DynamicLimits{}, check_params, scope);
  EXPECT_FALSE(blind_check.ok());
  EXPECT_EQ(blind_check.conflict_uav, 1);
  EXPECT_LT(blind_check.min_separation_m, 1.0);

  const TrajectoryPlan aware = opt.plan(TimePoint{}, start, goal, PlanOptions{.neighbours = &others});
  ASSERT_EQ(aware.status, PlanStatus::kOk) << aware.detail;
  const TrajectoryCheck aware_check = checkTrajectory(aware.trajectory, room.map, *room.esdf, DynamicLimits{}, check_params, scope);
  EXPECT_TRUE(aware_check.ok()) << aware_check.reason;
  EXPECT_GE(aware_check.min_separation_m, check_params.min_separation_m);
}

// Two drones that already stand closer than the minimum separation: a way apart is allowed,
// a way closer is not (before the relief each rejected everything and both hovered for good).
TEST(TrajectoryOptimizerTest, DronesAlreadyTooCloseMayMoveApartButNotCloser) {
  test::KnownRoom room(false);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kAStar));
  const PredictedPaths others{{.uav = 1, .trajectory = {}, .rest_position = Vec3(5.0, 3.0, 1.5)}};
  CheckScope scope;
  scope.neighbours = &others;
  const TrajectoryCheckParams check_params;
  const StartState start{Vec3(3.9, 3.0, 1.5), Vec3::Zero(), std::numbers::pi, 0.0};  // 1.1 m away
  const TrajectoryPlan away = opt.plan(TimePoint{}, start, {Vec3(2.0, 3.0, 1.5), std::numbers::pi});
  ASSERT_EQ(away.status, PlanStatus::kOk) << away.detail;
  const TrajectoryCheck away_check = checkTrajectory(away.trajectory, room.map, *room.esdf, DynamicLimits{}, check_params, scope);
  EXPECT_TRUE(away_check.ok()) << away_check.reason;
  const StartState facing{Vec3(3.9, 3.0, 1.5), Vec3::Zero(), 0.0, 0.0};
  const TrajectoryPlan closer = opt.plan(TimePoint{}, facing, {Vec3(4.3, 3.0, 1.5), 0.0});
  ASSERT_EQ(closer.status, PlanStatus::kOk) << closer.detail;
  const TrajectoryCheck closer_check = checkTrajectory(closer.trajectory, room.map, *room.esdf, DynamicLimits{}, check_params, scope);
  EXPECT_FALSE(closer_check.ok());
  EXPECT_EQ(closer_check.conflict_uav, 1);
}

// Largest distance of the trajectory from the polyline it was built on.
double deviationFromPath(const Trajectory& t, const std::vector<PoseWaypoint>& path) {
  double worst = 0.0;
  for (double s = 0.0; s <= t.duration(); s += 0.05) {
    const Vec3 p = t.at(s).position;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const Vec3 a = path[k].position, b = path[k + 1].position;
      const double u = std::clamp((p - a).dot(b - a) / std::max(1e-12, (b - a).squaredNorm()), 0.0, 1.0);
      best = std::min(best, (p - (a + u * (b - a))).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(TrajectoryOptimizerTest, FollowingTheSearchPathHugsItInsteadOfCuttingCorners) {
  test::KnownRoom room(true);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kAStar));
  const StartState start{Vec3(2, 2, 1.5), Vec3::Zero(), 0.0, 0.0};
  const PoseWaypoint goal{Vec3(8, 2, 1.5), 0.0};
  const TrajectoryPlan dense = opt.plan(TimePoint{}, start, goal, PlanOptions{.relax_heading = true, .follow_search_path = true});
  ASSERT_EQ(dense.status, PlanStatus::kOk) << dense.detail;
  const TrajectoryPlan smooth = opt.plan(TimePoint{}, start, goal, PlanOptions{.relax_heading = true});
  ASSERT_EQ(smooth.status, PlanStatus::kOk) << smooth.detail;
  const double hug = deviationFromPath(dense.trajectory, dense.initial_path);
  EXPECT_LT(hug, 0.1);
  EXPECT_LT(hug, deviationFromPath(smooth.unoptimised, smooth.initial_path));
  EXPECT_EQ(dense.iterations, 0) << "no optimisation";
  const TrajectoryCheck check = checkTrajectory(dense.trajectory, room.map, *room.esdf, DynamicLimits{}, TrajectoryCheckParams{},
                                                CheckScope{.field_of_view = false, .heading_relaxed = true});
  EXPECT_TRUE(check.ok()) << check.reason;
}

struct ModeCase {
  TrajectoryMode mode;
};

// Through the gap of the wall, arriving with a yaw across the flight direction.
TrajectoryPlan planThroughGap(const test::KnownRoom& room, TrajectoryMode mode) {
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(mode));
  return opt.plan(TimePoint{}, StartState{Vec3(2, 2, 1.5), Vec3::Zero(), 0.0, 0.0}, {Vec3(8, 2, 1.5), -std::numbers::pi / 2});
}

TEST(TrajectoryOptimizerTest, AStarModeKeepsClearanceLimitsAndTheFieldOfView) {
  test::KnownRoom room(true);
  const TrajectoryPlan plan = planThroughGap(room, TrajectoryMode::kAStar);
  ASSERT_EQ(plan.status, PlanStatus::kOk) << plan.detail;
  const TrajectoryOptimizerParams p = paramsFor(TrajectoryMode::kAStar);
  const TrajectoryCheck check = checkTrajectory(plan.trajectory, room.map, *room.esdf, p.limits, TrajectoryCheckParams{}, CheckScope{});
  EXPECT_TRUE(check.ok()) << check.reason;
  EXPECT_GE(check.min_clearance_m, 0.3);
  EXPECT_LE(check.max_speed_mps, 1.05 * p.limits.max_velocity_mps);
  EXPECT_LE(check.max_yaw_rate_radps, 1.05 * p.limits.max_yaw_rate_radps);
  EXPECT_EQ(check.fov_violation_s, 0.0);
  EXPECT_LT((plan.trajectory.at(plan.trajectory.duration()).position - Vec3(8, 2, 1.5)).norm(), 1e-6);
}

// NLopt's default L-BFGS memory (one correction pair per evaluation) spent most of the
// optimisation in its own vector products. The configured 20 pairs need more evaluations for
// the same descent; with them the optimum must stay as good as the old setting's.
TEST(TrajectoryOptimizerTest, TwentyCorrectionPairsReachTheOptimumOfAFullMemory) {
  test::KnownRoom room(true);
  const TrajectoryOptimizerParams bounded = paramsFor(TrajectoryMode::kAStar);
  TrajectoryOptimizerParams full = bounded;
  full.lbfgs_memory = 0;
  full.max_iterations = 300;
  const TrajectoryOptimizer opt(room.map, *room.esdf, bounded), opt_full(room.map, *room.esdf, full);
  const YawPath path = YawAwareAStar(room.map, *room.esdf, bounded.astar)
                           .search({Vec3(2, 2, 1.5), 0.0}, {Vec3(8, 2, 1.5), -std::numbers::pi / 2});
  ASSERT_EQ(path.status, SearchStatus::kFound);
  const UniformBspline init = opt.initialise(StartState{Vec3(2, 2, 1.5), Vec3::Zero(), 0.0, 0.0}, path.waypoints);
  const double dt = init.knotSpan();
  auto joint = [&](const Eigen::MatrixXd& q) { return opt.cost(q, dt, true, true, true, nullptr); };
  Eigen::MatrixXd q = init.controlPoints(), q_full = init.controlPoints();
  opt.optimise(q, dt, true);
  opt_full.optimise(q_full, dt, true);
  EXPECT_LT(joint(q_full), 0.5 * joint(init.controlPoints())) << "the reference did not optimise";
  EXPECT_LE(joint(q), 1.05 * joint(q_full)) << "initial " << joint(init.controlPoints());
}

TEST(TrajectoryOptimizerTest, BaselineYawIsPlannedSeparatelyAndLeavesTheFieldOfView) {
  test::KnownRoom room(true);
  const TrajectoryPlan plan = planThroughGap(room, TrajectoryMode::kBaseline);
  ASSERT_EQ(plan.status, PlanStatus::kOk) << plan.detail;
  const TrajectoryOptimizerParams p = paramsFor(TrajectoryMode::kBaseline);
  CheckScope scope;
  scope.field_of_view = false;  // the baseline does not promise it
  const TrajectoryCheck check = checkTrajectory(plan.trajectory, room.map, *room.esdf, p.limits, TrajectoryCheckParams{}, scope);
  EXPECT_TRUE(check.ok()) << check.reason;
  // The detour through the gap and the sideways goal yaw: FUEL's yaw cuts across the flight direction.
  EXPECT_GT(check.fov_violation_s, 0.5);
}

TEST(TrajectoryOptimizerTest, ConstrainedModeFromAStraightLineCannotPassTheWall) {
  test::KnownRoom room(true);
  const TrajectoryPlan plan = planThroughGap(room, TrajectoryMode::kConstrained);
  ASSERT_EQ(plan.status, PlanStatus::kOk);
  const TrajectoryCheck check = checkTrajectory(plan.trajectory, room.map, *room.esdf, DynamicLimits{}, TrajectoryCheckParams{}, CheckScope{});
  // A local optimiser started through the wall stays stuck in it: the check must reject it.
  EXPECT_FALSE(check.ok());
}

TEST(TrajectoryOptimizerTest, ALongRelaxedPlanTurnsToFaceItsMotionAndAShortHopFliesSideways) {
  test::KnownRoom room(false);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kAStar));
  const double sideways = std::numbers::pi / 2;  // facing +y, flying along +x
  CheckScope scope;
  scope.field_of_view = false;  // relaxed plans are not held to it: measure it instead
  scope.heading_relaxed = true;
  auto relaxed = [&](double length) {
    const TrajectoryPlan plan = opt.plan(TimePoint{}, {Vec3(1, 3, 1.5), Vec3::Zero(), sideways, 0.0},
                                         {Vec3(1 + length, 3, 1.5), sideways}, PlanOptions{.relax_heading = true});
    EXPECT_EQ(plan.status, PlanStatus::kOk) << plan.detail;
    return plan;
  };
  const TrajectoryPlan transit = relaxed(4.0);
  const TrajectoryCheck far = checkTrajectory(transit.trajectory, room.map, *room.esdf, DynamicLimits{}, TrajectoryCheckParams{}, scope);
  EXPECT_TRUE(far.ok()) << far.reason;
  EXPECT_LT(far.fov_violation_s, 0.3) << "a 4 m transit faces its motion";
  EXPECT_NEAR(angleDiff(transit.trajectory.at(transit.trajectory.duration()).yaw_rad, sideways), 0.0, 1e-6);
  const TrajectoryPlan hop = relaxed(0.8);
  const TrajectoryCheck near = checkTrajectory(hop.trajectory, room.map, *room.esdf, DynamicLimits{}, TrajectoryCheckParams{}, scope);
  EXPECT_TRUE(near.ok()) << near.reason;
  EXPECT_GT(near.fov_violation_s, 0.5) << "a pair's short sideways hop is flown as searched";
}

TEST(TrajectoryCheckTest, RejectsUnknownSpaceAndReportsWhere) {
  test::KnownRoom room(false);
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kConstrained));
  // The room is known only inside the box; the map ends at z = 3: leave through the ceiling.
  const UniformBspline s = opt.initialise({Vec3(2, 3, 2.0), Vec3::Zero(), 0.0, 0.0}, {{Vec3(2, 3, 2.0), 0.0}, {Vec3(3, 3, 3.4), 0.0}});
  CheckScope scope;
  scope.limits = false;  // the unoptimised climb breaks the acceleration limit first: the space is what is tested
  scope.field_of_view = false;
  const TrajectoryCheck check = checkTrajectory(Trajectory(TimePoint{}, s), room.map, *room.esdf, DynamicLimits{}, TrajectoryCheckParams{}, scope);
  EXPECT_FALSE(check.ok());
  // Leaving the known box, the first rule broken is a rule of space (the clearance comes first
  // to the edge of the known box).
  EXPECT_TRUE(check.failure == CheckFailure::kNearUnknown || check.failure == CheckFailure::kUnknownSpace ||
              check.failure == CheckFailure::kOutsideMap || check.failure == CheckFailure::kClearance)
      << enumName<CheckFailure>(check.failure, kCheckFailureNames);
  EXPECT_GT(check.first_failure_s, 0.0);
  EXPECT_FALSE(check.reason.empty());
}

TEST(TrajectoryCheckTest, StartReliefLetsADroneTooCloseToAWallLeaveButNotFollowIt) {
  test::KnownRoom room(true);  // wall voxels centred at x = 5.05
  const TrajectoryOptimizer opt(room.map, *room.esdf, paramsFor(TrajectoryMode::kConstrained));
  auto line = [&](const Vec3& from, const Vec3& to) {
    return Trajectory(TimePoint{}, opt.initialise({from, Vec3::Zero(), 0.0, 0.0}, {{from, 0.0}, {to, 0.0}}));
  };
  CheckScope scope;
  scope.field_of_view = false;  // unoptimised straight lines with a fixed yaw: only the clearance matters
  scope.limits = false;
  const TrajectoryCheckParams params;
  const DynamicLimits limits;
  // 0.33 m from the wall, under the 0.4 m clearance: moving away is the way out.
  const TrajectoryCheck away = checkTrajectory(line(Vec3(4.72, 2, 1.5), Vec3(3.2, 2, 1.5)), room.map, *room.esdf, limits, params, scope);
  EXPECT_TRUE(away.ok()) << away.reason;
  EXPECT_EQ(away.failure, CheckFailure::kNone);
  EXPECT_TRUE(away.reason.empty());
  EXPECT_LT(away.min_clearance_m, params.min_clearance_m);
  // ... but flying along the wall at that distance past the relief is not.
  const TrajectoryCheck along = checkTrajectory(line(Vec3(4.72, 1, 1.5), Vec3(4.72, 3, 1.5)), room.map, *room.esdf, limits, params, scope);
  EXPECT_FALSE(along.ok());
  EXPECT_EQ(along.failure, CheckFailure::kClearance) << along.reason;
  EXPECT_NE(along.reason.find("clearance"), std::string::npos) << along.reason;
  EXPECT_GT(along.first_failure_s, 0.0);
  // Closer than the body radius and margin (0.2 m): no relief at all.
  const TrajectoryCheck touching = checkTrajectory(line(Vec3(4.85, 2, 1.5), Vec3(3.2, 2, 1.5)), room.map, *room.esdf, limits, params, scope);
  EXPECT_FALSE(touching.ok());
  EXPECT_EQ(touching.first_failure_s, 0.0);
  // Towards the wall from the reduced clearance: rejected within the relief too.
  const TrajectoryCheck closer = checkTrajectory(line(Vec3(4.72, 2, 1.5), Vec3(4.78, 2.5, 1.5)), room.map, *room.esdf, limits, params, scope);
  EXPECT_FALSE(closer.ok());
}

}  // namespace
}  // namespace parallax::trajectory
