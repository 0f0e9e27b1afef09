#include "sensing/optical_flow_sensor.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "src/world/primitives.h"

namespace hoverguard {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Quaterniond YawPitchRoll(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

// Section V's wall: the plane x = 0 with n0 = -e1, the obstacle on the x > 0 side.
const Eigen::Vector3d kN0 = -Eigen::Vector3d::UnitX();
WorldModel Wall() {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, {2.0, 200.0, 200.0}));
  world.objects.back().id = 4;
  return world;
}

TEST(OpticalFlowSensor, NormalFlowInFrontOfAWallIsMinusDDotOverD) {
  const EmbreeScene scene(Wall());
  OpticalFlowConfig config;
  config.mount.p_BS = Eigen::Vector3d(0.1, 0.0, -0.05);
  const OpticalFlowSensor sensor(config);
  std::mt19937_64 rng(1);
  const Eigen::Quaterniond q_IB = YawPitchRoll(20 * kDeg, -8 * kDeg, 5 * kDeg);
  const Eigen::Vector3d xdot(3.0, -1.0, 0.5);
  for (double x : {-9.0, -6.0, -3.0, -1.0}) {
    const Eigen::Vector3d p_IB(x, 1.0, -2.0);
    OpticalFlowMeasurement m;
    sensor.Measure(scene, p_IB, q_IB, xdot, 4.0, rng, &m);
    const double d = kN0.dot(m.T_IS.translation());  // d = <p, n0> - c, c = 0 for x = 0
    const double d_dot = xdot.dot(kN0);
    ASSERT_EQ(m.readings.size(), 5u);
    int seen = 0;
    for (const FlowReading& r : m.readings) {
      const double c = -r.eta_I.dot(kN0);
      if (c <= 0.0 || d / c > config.max_range) {  // the wall is out of this direction's range
        EXPECT_EQ(r.status, ReturnStatus::kMiss) << "at x = " << x;
        continue;
      }
      ++seen;
      ASSERT_EQ(r.status, ReturnStatus::kHit) << "at x = " << x;
      EXPECT_EQ(r.object_id, 4);
      EXPECT_NEAR(r.depth * c, d, 1e-5);  // lambda_i c_i = d on a plane
      EXPECT_TRUE(r.phi_I.isApprox(xdot / r.depth, 1e-12));
    }
    // From 9 m, cameras 30 deg off the normal (plus the attitude) no longer see the wall.
    EXPECT_EQ(seen, x < -8.0 ? 2 : 5) << "at x = " << x;
    const NormalFlow flow = EstimateNormalFlow(m, kN0);
    ASSERT_EQ(flow.status, NormalFlowStatus::kOk);
    EXPECT_EQ(flow.directions_used, seen);
    EXPECT_NEAR(flow.phi_perp, -d_dot / d, 1e-5 * std::abs(d_dot / d)) << "at x = " << x;
    EXPECT_TRUE(flow.phi_I.isApprox(xdot / d, 1e-5)) << flow.phi_I.transpose();
  }
}

TEST(OpticalFlowSensor, IntegratedNormalFlowGivesLnDOverD0AsInLemma2) {
  // rho_dot = -phi_perp, so rho = ln(d / d0) (proof of Lemma 2): fly at the wall at 2 m/s.
  const EmbreeScene scene(Wall());
  const OpticalFlowSensor sensor(OpticalFlowConfig{});
  std::mt19937_64 rng(2);
  const Eigen::Vector3d xdot(2.0, 0.3, 0.0);
  const double dt = 1e-3, d0 = 9.0;
  double rho = 0.0;
  OpticalFlowMeasurement m;
  double phi_prev = 0.0;
  for (int k = 0; k <= 3000; ++k) {  // 3 s: from 9 m to 3 m
    const Eigen::Vector3d p(-d0 + xdot.x() * k * dt, xdot.y() * k * dt, -1.0);
    sensor.Measure(scene, p, Eigen::Quaterniond::Identity(), xdot, k * dt, rng, &m);
    const NormalFlow flow = EstimateNormalFlow(m, kN0);
    ASSERT_EQ(flow.status, NormalFlowStatus::kOk);
    if (k > 0) rho += -0.5 * (phi_prev + flow.phi_perp) * dt;  // trapezoid
    phi_prev = flow.phi_perp;
  }
  EXPECT_NEAR(rho, std::log(3.0 / d0), 1e-5);
}

TEST(OpticalFlowSensor, OneDirectionAlongTheNormalIsEnough) {
  const EmbreeScene scene(Wall());
  OpticalFlowConfig config;
  config.directions_S = {Eigen::Vector3d::UnitX()};
  std::mt19937_64 rng(3);
  OpticalFlowMeasurement m;
  OpticalFlowSensor(config).Measure(scene, {-5, 0, 0}, Eigen::Quaterniond::Identity(), {1, 0.5, 0},
                                    0.0, rng, &m);
  ASSERT_EQ(m.readings.front().status, ReturnStatus::kHit);
  const NormalFlow flow = EstimateNormalFlow(m, kN0);
  ASSERT_EQ(flow.status, NormalFlowStatus::kOk);
  EXPECT_NEAR(flow.phi_perp, 1.0 / 5.0, 1e-6);
}

TEST(OpticalFlowSensor, WallsBeyondMaxRangeOrBehindAreNotSeen) {
  const EmbreeScene scene(Wall());
  const OpticalFlowSensor sensor(OpticalFlowConfig{});  // max_range 10 m
  std::mt19937_64 rng(4);
  OpticalFlowMeasurement m;
  sensor.Measure(scene, {-12, 0, 0}, Eigen::Quaterniond::Identity(), {1, 0, 0}, 0.0, rng, &m);
  for (const FlowReading& r : m.readings) EXPECT_EQ(r.status, ReturnStatus::kMiss);
  EXPECT_EQ(EstimateNormalFlow(m, kN0).status, NormalFlowStatus::kNotSeen);
  EXPECT_EQ(EstimateNormalFlow(m, kN0).directions_used, 0);
  // Looking away from the wall (yawed 180 deg) at 3 m: nothing in view.
  sensor.Measure(scene, {-3, 0, 0}, YawPitchRoll(M_PI, 0, 0), {1, 0, 0}, 0.0, rng, &m);
  for (const FlowReading& r : m.readings) EXPECT_EQ(r.status, ReturnStatus::kMiss);
}

TEST(OpticalFlowSensor, NoisyFlowIsUnbiasedAndSeeded) {
  const EmbreeScene scene(Wall());
  OpticalFlowConfig config;
  config.flow_sigma = 0.02;
  const OpticalFlowSensor sensor(config);
  const Eigen::Vector3d xdot(1.5, 0.0, 0.2), p(-5.0, 0.0, -1.0);
  const double truth = 1.5 / 5.0;
  std::mt19937_64 rng(5);
  double sum = 0.0, sum2 = 0.0;
  const int n = 4000;
  OpticalFlowMeasurement m;
  for (int k = 0; k < n; ++k) {
    sensor.Measure(scene, p, Eigen::Quaterniond::Identity(), xdot, 0.0, rng, &m);
    const double e = EstimateNormalFlow(m, kN0).phi_perp - truth;
    sum += e;
    sum2 += e * e;
  }
  // All five cameras see the wall, c = 1 and 4 x cos 30 deg: sum c^2 = 4, so the estimate's
  // standard deviation is flow_sigma sqrt(sum c^2) / sum c^2 = flow_sigma / 2.
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  const double expected_sigma = 0.5 * config.flow_sigma;
  EXPECT_LT(std::abs(sigma - expected_sigma), 3.0 * expected_sigma / std::sqrt(2.0 * n));
  EXPECT_LT(std::abs(mean), 3.0 * expected_sigma / std::sqrt(n));
  std::mt19937_64 a(6), b(6);
  OpticalFlowMeasurement ma, mb;
  sensor.Measure(scene, p, Eigen::Quaterniond::Identity(), xdot, 0.0, a, &ma);
  sensor.Measure(scene, p, Eigen::Quaterniond::Identity(), xdot, 0.0, b, &mb);
  for (std::size_t i = 0; i < ma.readings.size(); ++i) EXPECT_EQ(ma.readings[i].phi_I, mb.readings[i].phi_I);
}

TEST(OpticalFlowSensor, ValidateNamesTheField) {
  OpticalFlowConfig config;
  config.max_range = 0.0;
  try {
    config.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "optical_flow.max_range = 0: must be finite and > 0");
  }
  config = OpticalFlowConfig{};
  config.flow_sigma = -1.0;
  EXPECT_THROW(OpticalFlowSensor{config}, std::invalid_argument);
  config = OpticalFlowConfig{};
  config.directions_S.push_back(Eigen::Vector3d::Zero());
  try {
    config.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "optical_flow.directions_S[5]: must be finite and non-zero (norm = 0)");
  }
}

}  // namespace
}  // namespace hoverguard

namespace hoverguard {
namespace {

// Per plane (MeasureNormalFlow): flying at Section V's wall at a known velocity, the camera
// looking along -n0 sees the wall at depth d, so phi_perp = -d_dot/d exactly (to Embree's float
// depth, ~1e-7 relative), whatever the attitude and the velocity's part along the wall.
TEST(MeasureNormalFlow, OnAnAnalyticApproachToAWallIsMinusDDotOverD) {
  const EmbreeScene scene(Wall());
  OpticalFlowConfig config;
  const OpticalFlowSensor sensor(config);
  std::mt19937_64 rng(11);
  const Plane wall{3, kN0, 0.0};  // d = <p, n0> - c = -x
  const Eigen::Vector3d xdot(2.5, -0.7, 0.3);  // d_dot = <xdot, n0> = -2.5 m/s
  const Eigen::Quaterniond q = YawPitchRoll(30 * kDeg, 10 * kDeg, -5 * kDeg);
  const double x0 = -9.5, dt = 0.01;
  for (int k = 0; k <= 350; ++k) {  // from 9.5 m to 0.75 m
    const Eigen::Vector3d p(x0 + xdot.x() * k * dt, 2.0 + xdot.y() * k * dt, -1.5 + xdot.z() * k * dt);
    const double d = wall.Distance(p), d_dot = wall.DistanceRate(xdot);
    const NormalFlowReading r = MeasureNormalFlow(sensor, scene, p, q, xdot, wall, rng);
    ASSERT_TRUE(r.valid) << "at d = " << d;
    EXPECT_EQ(r.plane_id, 3);
    EXPECT_NEAR(r.phi_perp, -d_dot / d, 1e-6 * std::abs(d_dot / d)) << "at d = " << d;
  }
  // Moving away: negative flow; moving along the wall: none.
  EXPECT_NEAR(MeasureNormalFlow(sensor, scene, {-4, 0, 0}, q, {-2, 0, 0}, wall, rng).phi_perp, -0.5, 1e-6);
  EXPECT_NEAR(MeasureNormalFlow(sensor, scene, {-4, 0, 0}, q, {0, 3, 1}, wall, rng).phi_perp, 0.0, 1e-12);
}

TEST(MeasureNormalFlow, NothingInViewGivesNoReading) {
  const EmbreeScene scene(Wall());
  OpticalFlowConfig config;
  config.max_range = 5.0;
  const OpticalFlowSensor sensor(config);
  std::mt19937_64 rng(12);
  const Plane wall{1, kN0, 0.0};
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  EXPECT_FALSE(MeasureNormalFlow(sensor, scene, {-6, 0, 0}, level, {1, 0, 0}, wall, rng).valid);
  EXPECT_TRUE(MeasureNormalFlow(sensor, scene, {-4.9, 0, 0}, level, {1, 0, 0}, wall, rng).valid);
  // A plane whose -n points away from every surface (a stale plane behind the vehicle).
  const Plane behind{2, -kN0, -10.0};
  const NormalFlowReading none = MeasureNormalFlow(sensor, scene, {-3, 0, 0}, level, {1, 0, 0}, behind, rng);
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.phi_perp, 0.0);
  EXPECT_THROW(MeasureNormalFlow(sensor, scene, {-3, 0, 0}, level, {1, 0, 0},
                                 Plane{4, Eigen::Vector3d(2, 0, 0), 0.0}, rng),
               std::invalid_argument);
}

TEST(MeasureNormalFlow, NoiseIsFlowSigmaAlongTheNormalAndSeeded) {
  const EmbreeScene scene(Wall());
  OpticalFlowConfig config;
  config.flow_sigma = 0.05;
  const OpticalFlowSensor sensor(config);
  const Plane wall{1, kN0, 0.0};
  const double truth = 2.0 / 4.0;
  std::mt19937_64 rng(13);
  const int n = 4000;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double e = MeasureNormalFlow(sensor, scene, {-4, 0, -1}, Eigen::Quaterniond::Identity(),
                                       {2, 0, 0}, wall, rng).phi_perp - truth;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(sigma - config.flow_sigma), 3.0 * config.flow_sigma / std::sqrt(2.0 * n));
  EXPECT_LT(std::abs(mean), 3.0 * config.flow_sigma / std::sqrt(n));
  std::mt19937_64 a(14), b(14);
  EXPECT_EQ(MeasureNormalFlow(sensor, scene, {-4, 0, -1}, Eigen::Quaterniond::Identity(), {2, 0, 0}, wall, a).phi_perp,
            MeasureNormalFlow(sensor, scene, {-4, 0, -1}, Eigen::Quaterniond::Identity(), {2, 0, 0}, wall, b).phi_perp);
}

TEST(OpticalFlowConfig, RefusesANonPositiveRate) {
  OpticalFlowConfig config;
  config.rate_hz = 0.0;
  try {
    config.Validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("optical_flow.rate_hz = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoverguard
