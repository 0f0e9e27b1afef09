// ArduPilot's sqrt_controller and get_max_speed (control/ac_avoid_math.h) against hand values.
#include "control/ac_avoid_math.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hoverguard::ac_avoid {
namespace {

// kP = 1 /s, A = 100 cm/s^2 (Copter's defaults inside simple avoidance): L = A / kP^2 = 100 cm.
TEST(AcAvoidMath, SqrtControllerIsLinearWithinAOverPSquared) {
  EXPECT_DOUBLE_EQ(SqrtController(50.0, 1.0, 100.0, 0.0), 50.0);
  EXPECT_DOUBLE_EQ(SqrtController(-50.0, 1.0, 100.0, 0.0), -50.0);
  EXPECT_DOUBLE_EQ(SqrtController(100.0, 1.0, 100.0, 0.0), 100.0);  // the joint: A / p = 100
}

TEST(AcAvoidMath, SqrtControllerBeyondTheJointIsTheBrakingSpeed) {
  // sqrt(2 A (e - L / 2)) = sqrt(2 100 250) = 223.607 cm/s at e = 300 cm.
  EXPECT_NEAR(SqrtController(300.0, 1.0, 100.0, 0.0), std::sqrt(50000.0), 1e-9);
  EXPECT_NEAR(SqrtController(-300.0, 1.0, 100.0, 0.0), -std::sqrt(50000.0), 1e-9);
  // Continuous at the joint: just beyond L the sqrt branch gives A / p as well.
  EXPECT_NEAR(SqrtController(100.0 + 1e-9, 1.0, 100.0, 0.0), 100.0, 1e-6);
  // p = 2: L = 25; e = 125: sqrt(2 100 112.5) = 150.
  EXPECT_NEAR(SqrtController(125.0, 2.0, 100.0, 0.0), 150.0, 1e-9);
}

TEST(AcAvoidMath, SqrtControllerIsClampedToErrorOverDt) {
  // p e = 500 would overshoot 0.5 in one 2 ms step: clamped to 0.5 / 0.002 = 250.
  EXPECT_DOUBLE_EQ(SqrtController(0.5, 1000.0, 1e6, 0.002), 250.0);
  EXPECT_DOUBLE_EQ(SqrtController(-0.5, 1000.0, 1e6, 0.002), -250.0);
  EXPECT_DOUBLE_EQ(SqrtController(50.0, 1.0, 100.0, 0.002), 50.0);  // far from the clamp
}

TEST(AcAvoidMath, SqrtControllerDegenerateGains) {
  EXPECT_DOUBLE_EQ(SqrtController(50.0, 2.0, 0.0, 0.0), 100.0);               // A = 0: p e
  EXPECT_DOUBLE_EQ(SqrtController(50.0, 0.0, 100.0, 0.0), 100.0);             // p = 0: sqrt(2 A e)
  EXPECT_DOUBLE_EQ(SqrtController(-50.0, 0.0, 100.0, 0.0), -100.0);
  EXPECT_DOUBLE_EQ(SqrtController(0.0, 0.0, 100.0, 0.0), 0.0);
}

TEST(AcAvoidMath, MaxSpeedStopsWithinTheDistance) {
  EXPECT_DOUBLE_EQ(MaxSpeed(0.0, 100.0, 200.0, 0.002), 200.0);  // kP = 0: sqrt(2 A d)
  EXPECT_NEAR(MaxSpeed(1.0, 100.0, 300.0, 0.002), std::sqrt(50000.0), 1e-9);
  EXPECT_DOUBLE_EQ(MaxSpeed(1.0, 100.0, 0.0, 0.002), 0.0);
  // Braking at A from the sqrt branch's speed takes v^2 / 2A = d - L/2 <= d.
  for (double d : {150.0, 400.0, 1000.0}) {
    const double v = MaxSpeed(1.0, 100.0, d, 0.002);
    EXPECT_NEAR(v * v / 200.0, d - 50.0, 1e-9);
  }
}

TEST(AcAvoidMath, EpsilonTestsFollowApMath) {
  EXPECT_TRUE(IsZero(1e-8));
  EXPECT_FALSE(IsZero(1e-6));
  EXPECT_TRUE(IsPositive(kFltEpsilon));
  EXPECT_FALSE(IsPositive(1e-8));
  EXPECT_TRUE(IsNegative(-1e-6));
  EXPECT_FALSE(IsNegative(-1e-8));
}

}  // namespace
}  // namespace hoverguard::ac_avoid
