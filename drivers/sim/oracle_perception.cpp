#include "drivers/sim/oracle_perception.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "core/common/random.h"

namespace parallax::sim {

void OracleDepthParams::visit(ParamVisitor& v) {
  v.value("relative_noise", relative_noise, ParamRange::between(0.0, 0.5));
  v.value("no_return_is_free", no_return_is_free);
}
void OracleDepthParams::validate() const {}

void OracleOdometryParams::visit(ParamVisitor& v) {
  v.value("position_noise_m", position_noise_m, ParamRange::between(0.0, 1.0));
  v.value("yaw_noise_rad", yaw_noise_rad, ParamRange::between(0.0, 0.5));
}
void OracleOdometryParams::validate() const {}

OracleDepthEstimator::OracleDepthEstimator(const SimWorld& world, const OracleDepthParams& params)
    : world_(world), params_(params) {
  validateParams(params_);
}

void OracleDepthEstimator::submit(const perception::DepthRequest& request) {
  perception::DepthResult r;
  r.request_id = request.id;
  r.uav = request.uav;
  r.T_W_C = request.reference.T_W_C_estimate;
  const auto truth = world_.frameCameraPose(request.uav, request.reference.frame.sequence);
  if (!truth) {
    done_.push_back(perception::DepthResult::failed(
        request, perception::DepthStatus::kNoImage,
        "frame " + std::to_string(request.reference.frame.sequence) + " is too old for the oracle"));
    return;
  }
  r.depth = world_.renderDepth(*truth);  // 0 where the ray hits nothing
  if (params_.no_return_is_free) {
    for (float& z : std::span(r.depth.data(), r.depth.size())) {
      if (z == 0.0f) z = std::numeric_limits<float>::infinity();
    }
  }
  if (params_.relative_noise > 0.0) {
    const std::uint64_t base = deriveSeed(world_.params().seed, "oracle-depth",
                                          (std::uint64_t(request.uav) << 40) | request.reference.frame.sequence);
    for (std::size_t i = 0; i < r.depth.size(); ++i) {
      float& z = r.depth.data()[i];
      if (z > 0.0f && std::isfinite(z)) z *= float(1.0 + params_.relative_noise * hashToGaussian(mix64(base + i)));
    }
  }
  std::size_t valid = 0;
  for (std::size_t i = 0; i < r.depth.size(); ++i) valid += r.depth.data()[i] > 0.0f;
  r.valid_fraction = double(valid) / double(std::max<std::size_t>(1, r.depth.size()));
  r.status = perception::DepthStatus::kOk;
  done_.push_back(std::move(r));
}

std::vector<perception::DepthResult> OracleDepthEstimator::takeResults() {
  std::vector<perception::DepthResult> out;
  out.swap(done_);
  return out;
}

OracleOdometry::OracleOdometry(const SimWorld& world, UavId uav, const OracleOdometryParams& params)
    : world_(world), uav_(uav), params_(params) {
  validateParams(params_);
}

Vec3 OracleOdometry::positionNoise(std::uint64_t key) const {
  if (params_.position_noise_m <= 0.0) return Vec3::Zero();
  const std::uint64_t h = deriveSeed(world_.params().seed, "oracle-odometry", (std::uint64_t(uav_) << 48) ^ key);
  return params_.position_noise_m * Vec3(hashToGaussian(mix64(h + 1)), hashToGaussian(mix64(h + 2)), hashToGaussian(mix64(h + 3)));
}

double OracleOdometry::yawNoise(std::uint64_t key) const {
  if (params_.yaw_noise_rad <= 0.0) return 0.0;
  const std::uint64_t h = deriveSeed(world_.params().seed, "oracle-odometry-yaw", (std::uint64_t(uav_) << 48) ^ key);
  return params_.yaw_noise_rad * hashToGaussian(h);
}

std::optional<perception::OdometryEstimate> OracleOdometry::latest() const {
  const DroneState& s = world_.droneState(uav_);
  const auto key = static_cast<std::uint64_t>(world_.now().time_since_epoch().count());
  perception::OdometryEstimate e;
  e.stamp = world_.now();
  e.position_W = s.position_W + positionNoise(key);
  e.velocity_W = s.velocity_W;
  e.yaw_rad = wrapAngle(s.yaw_rad + yawNoise(key));
  return e;
}

std::optional<Pose> OracleOdometry::cameraPoseOfFrame(std::uint64_t sequence) const {
  auto truth = world_.frameCameraPose(uav_, sequence);
  if (!truth || (params_.position_noise_m <= 0.0 && params_.yaw_noise_rad <= 0.0)) return truth;
  const std::uint64_t key = ~sequence;
  Pose T = *truth;
  T.translation() += positionNoise(key);
  T.linear() = Eigen::AngleAxisd(yawNoise(key), Vec3::UnitZ()).toRotationMatrix() * T.linear();
  return T;
}

}  // namespace parallax::sim
