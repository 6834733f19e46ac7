// The drone's readings as the odometry integrates them (core/perception/dji_readings.h).
#include <gtest/gtest.h>

#include <numbers>

#include "core/perception/dji_readings.h"

namespace parallax::perception {
namespace {

TimePoint at(double s) { return TimePoint{} + fromSeconds(s); }

Telemetry reading(double t, const Vec3& v, double yaw = 0.0, double height = 0.0) {
  Telemetry r;
  r.stamp = at(t);
  r.velocity_W_mps = v;
  r.yaw_rad = yaw;
  r.height_m = height;
  return r;
}

const ReadingsNoise kNoise{.velocity_random_walk_m_per_sqrt_s = 0.015, .velocity_bias_mps = 0.005,
                           .displacement_sigma_floor_m = 0.003, .yaw_sigma_rad = 0.0035};

TEST(DjiReadingsTest, TheVelocityIsIntegratedExactlyThroughTheReadings) {
  DjiReadings r(kNoise);
  EXPECT_TRUE(r.displacement(at(0.0), at(1.0)).isZero()) << "no readings: no motion";
  // 0 -> 1 m/s along x over a second, then held.
  ASSERT_TRUE(r.add(reading(0.0, Vec3::Zero()), at(0.0)));
  ASSERT_TRUE(r.add(reading(1.0, Vec3(1, 0, 0)), at(1.0)));
  EXPECT_NEAR(r.displacement(at(0.0), at(1.0)).x(), 0.5, 1e-12) << "the trapezoid of a linear ramp";
  EXPECT_NEAR(r.displacement(at(0.5), at(1.0)).x(), 0.375, 1e-12);
  EXPECT_NEAR(r.displacement(at(1.0), at(3.0)).x(), 2.0, 1e-12) << "held after the last reading";
  EXPECT_TRUE(r.displacement(at(2.0), at(1.0)).isZero());
  EXPECT_FALSE(r.add(reading(0.5, Vec3(9, 9, 9)), at(0.5))) << "out of order: ignored";
  EXPECT_NEAR(r.displacement(at(0.0), at(1.0)).x(), 0.5, 1e-12);
}

TEST(DjiReadingsTest, OldReadingsGoButTwoStay) {
  DjiReadings r(kNoise);
  for (int i = 0; i <= 50; ++i) r.add(reading(0.1 * i, Vec3::Zero(), 0.0, 0.1 * i), at(0.1 * i));
  EXPECT_GE(toSeconds(r.oldest().stamp), 5.0 - 1.0 - 0.1 - 1e-9) << "a second before what is kept from";
  EXPECT_LE(toSeconds(r.oldest().stamp), 5.0 - 1.0 + 1e-9);
  EXPECT_DOUBLE_EQ(r.heightAt(at(4.66)), r.nearest(at(4.66))->height_m);
  EXPECT_NEAR(r.heightAt(at(4.66)), 4.7, 1e-9) << "the nearest reading's height";
}

TEST(DjiReadingsTest, TheYawIsInterpolatedAcrossTheWrapAndExtrapolatedWithAWiderSigma) {
  DjiReadings r(kNoise);
  const double pi = std::numbers::pi;
  r.add(reading(0.0, Vec3::Zero(), pi - 0.1), at(0.0));
  r.add(reading(0.1, Vec3::Zero(), -pi + 0.1), at(0.1));  // turned 0.2 rad through ±π
  EXPECT_NEAR(std::abs(r.yawAt(at(0.05))), pi, 1e-9) << "halfway, the short way round";
  EXPECT_NEAR(r.yawRate(), 2.0, 1e-9);
  EXPECT_NEAR(r.yawAt(at(0.15)), -pi + 0.2, 1e-9) << "past the last reading at its rate";
  EXPECT_DOUBLE_EQ(r.yawSigmaAt(at(0.05)), kNoise.yaw_sigma_rad);
  EXPECT_NEAR(r.yawSigmaAt(at(0.15)), kNoise.yaw_sigma_rad + 0.5 * 2.0 * 0.05, 1e-12);
  EXPECT_GT(r.displacementSigma(4.0), r.displacementSigma(1.0));
  EXPECT_DOUBLE_EQ(r.displacementSigma(-1.0), kNoise.displacement_sigma_floor_m) << "no time: the floor";
}

}  // namespace
}  // namespace parallax::perception
