// Tests of src/vehicle/actuator_limits.h: thrust and per-axis rate saturation with flags.

#include "src/vehicle/actuator_limits.h"

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

using Eigen::Vector3d;

ActuatorLimits Limits() {
  ActuatorLimits l;
  l.enabled = true;
  l.thrust_min = 1.0;
  l.thrust_max = 30.0;
  l.rate_max_roll_pitch = 4.0;
  l.rate_max_yaw = 2.0;
  return l;
}

TEST(ActuatorLimits, CommandInsideBoundsPassesUnchangedWithoutFlags) {
  const Vector3d w(3.9, -3.9, 1.9);
  const SaturatedCommand out = ApplyActuatorLimits(Limits(), 20.0, w);
  EXPECT_EQ(out.thrust, 20.0);
  EXPECT_EQ(out.omega_d_B, w);
  EXPECT_FALSE(out.thrust_saturated);
  EXPECT_FALSE(out.rate_saturated);
}

TEST(ActuatorLimits, ThrustAboveMaxIsClampedToMax) {
  const SaturatedCommand out = ApplyActuatorLimits(Limits(), 55.0, Vector3d::Zero());
  EXPECT_EQ(out.thrust, 30.0);
  EXPECT_TRUE(out.thrust_saturated);
  EXPECT_FALSE(out.rate_saturated);
}

TEST(ActuatorLimits, ThrustBelowMinIsClampedToMin) {
  const SaturatedCommand negative = ApplyActuatorLimits(Limits(), -5.0, Vector3d::Zero());
  EXPECT_EQ(negative.thrust, 1.0);
  EXPECT_TRUE(negative.thrust_saturated);
  const SaturatedCommand small = ApplyActuatorLimits(Limits(), 0.5, Vector3d::Zero());
  EXPECT_EQ(small.thrust, 1.0);
  EXPECT_TRUE(small.thrust_saturated);
}

TEST(ActuatorLimits, ThrustExactlyAtBoundIsNotFlagged) {
  const SaturatedCommand at_max = ApplyActuatorLimits(Limits(), 30.0, Vector3d::Zero());
  EXPECT_EQ(at_max.thrust, 30.0);
  EXPECT_FALSE(at_max.thrust_saturated);
  const SaturatedCommand at_min = ApplyActuatorLimits(Limits(), 1.0, Vector3d::Zero());
  EXPECT_EQ(at_min.thrust, 1.0);
  EXPECT_FALSE(at_min.thrust_saturated);
}

TEST(ActuatorLimits, RollAndPitchRatesClampedToRollPitchBound) {
  const SaturatedCommand out = ApplyActuatorLimits(Limits(), 10.0, Vector3d(7.0, -9.0, 0.5));
  EXPECT_EQ(out.omega_d_B, Vector3d(4.0, -4.0, 0.5));
  EXPECT_TRUE(out.rate_saturated);
  EXPECT_FALSE(out.thrust_saturated);
}

TEST(ActuatorLimits, YawRateClampedToYawBoundIndependently) {
  // 3.0 is inside the roll/pitch bound but outside the yaw bound.
  const SaturatedCommand pos = ApplyActuatorLimits(Limits(), 10.0, Vector3d(3.0, 3.0, 3.0));
  EXPECT_EQ(pos.omega_d_B, Vector3d(3.0, 3.0, 2.0));
  EXPECT_TRUE(pos.rate_saturated);
  const SaturatedCommand neg = ApplyActuatorLimits(Limits(), 10.0, Vector3d(0.0, 0.0, -2.5));
  EXPECT_EQ(neg.omega_d_B, Vector3d(0.0, 0.0, -2.0));
  EXPECT_TRUE(neg.rate_saturated);
}

TEST(ActuatorLimits, SingleAxisSaturationSetsRateFlag) {
  for (int axis = 0; axis < 3; ++axis) {
    Vector3d w = Vector3d::Zero();
    w[axis] = 100.0;
    const SaturatedCommand out = ApplyActuatorLimits(Limits(), 10.0, w);
    Vector3d expected = Vector3d::Zero();
    expected[axis] = axis < 2 ? 4.0 : 2.0;
    EXPECT_EQ(out.omega_d_B, expected) << "axis " << axis;
    EXPECT_TRUE(out.rate_saturated) << "axis " << axis;
  }
}

TEST(ActuatorLimits, BothSaturationsTogether) {
  const SaturatedCommand out = ApplyActuatorLimits(Limits(), 100.0, Vector3d(-10.0, 1.0, 10.0));
  EXPECT_EQ(out.thrust, 30.0);
  EXPECT_EQ(out.omega_d_B, Vector3d(-4.0, 1.0, 2.0));
  EXPECT_TRUE(out.thrust_saturated);
  EXPECT_TRUE(out.rate_saturated);
}

TEST(ActuatorLimits, DisabledLimitsAreTheIdentity) {
  ActuatorLimits l = Limits();
  l.enabled = false;
  const Vector3d w(-50.0, 70.0, 30.0);
  const SaturatedCommand out = ApplyActuatorLimits(l, -12.0, w);
  EXPECT_EQ(out.thrust, -12.0);
  EXPECT_EQ(out.omega_d_B, w);
  EXPECT_FALSE(out.thrust_saturated);
  EXPECT_FALSE(out.rate_saturated);
}

TEST(ActuatorLimits, DefaultLimitsClampToTwiceDefaultWeight) {
  const ActuatorLimits defaults;
  const SaturatedCommand out = ApplyActuatorLimits(defaults, 1000.0, Vector3d(5.0, -5.0, 5.0));
  EXPECT_DOUBLE_EQ(out.thrust, 49.05);
  EXPECT_EQ(out.omega_d_B, Vector3d(4.0, -4.0, 2.0));
}

}  // namespace
}  // namespace hoverguard
