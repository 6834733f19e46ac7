#pragma once
// Oracle estimators for planner experiments: depth and poses read from the simulator, with
// optional noise, behind the same interfaces the real estimators implement. They let the
// planner be evaluated apart from perception (the paper's planning experiments), and give the
// perception estimators a reference.

#include <cstdint>

#include "core/common/params.h"
#include "core/perception/depth_estimator.h"
#include "core/perception/odometry.h"
#include "drivers/sim/sim_world.h"

namespace parallax::sim {

struct OracleDepthParams {
  double relative_noise = 0.0;  // sigma of the depth noise as a share of the depth
  // Pixels that see no surface (the sky, space beyond the scene) as +inf: "nothing within
  // range", free up to the map's ray length. This is FUEL's rule for a depth camera's missing
  // returns, and what a learned estimator gives for the sky (a far depth). false: no estimate.
  bool no_return_is_free = true;
  void visit(ParamVisitor& v);
  void validate() const;
};

/// Renders the true depth of the reference view; inserted with the estimated pose.
class OracleDepthEstimator final : public perception::DepthEstimator {
 public:
  OracleDepthEstimator(const SimWorld& world, const OracleDepthParams& params);
  std::string_view name() const override { return "oracle"; }
  void submit(const perception::DepthRequest& request) override;
  std::vector<perception::DepthResult> takeResults() override;

 private:
  const SimWorld& world_;
  OracleDepthParams params_;
  std::vector<perception::DepthResult> done_;
};

struct OracleOdometryParams {
  double position_noise_m = 0.0;  // white noise per estimate, sigma per axis
  double yaw_noise_rad = 0.0;
  void visit(ParamVisitor& v);
  void validate() const;
};

/// Ground truth of one drone with optional white noise (reproducible from the world's seed).
class OracleOdometry final : public perception::Odometry {
 public:
  OracleOdometry(const SimWorld& world, UavId uav, const OracleOdometryParams& params);
  std::string_view name() const override { return "oracle"; }
  void addTelemetry(const Telemetry&) override {}
  void addFrame(const CameraFrame&) override {}
  std::optional<perception::OdometryEstimate> latest() const override;
  std::optional<Pose> cameraPoseOfFrame(std::uint64_t sequence) const override;

 private:
  Vec3 positionNoise(std::uint64_t key) const;
  double yawNoise(std::uint64_t key) const;
  const SimWorld& world_;
  UavId uav_;
  OracleOdometryParams params_;
};

}  // namespace parallax::sim
