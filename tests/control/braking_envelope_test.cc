#include "control/braking_envelope.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

Plane Wall(int id, const Eigen::Vector3d& n, double c) {
  Plane plane;
  plane.id = id;
  plane.n_I = n.normalized();
  plane.c = c;
  return plane;
}

double Eta(const Eigen::Vector3d& stick, const Plane& plane) { return -stick.dot(plane.n_I); }

TEST(BrakingEnvelope, AllowedApproachSpeedMatchesHandValues) {
  BrakingEnvelopeParams p;  // a = 4, tau = 0.4, d_stop = 0.6
  EXPECT_NEAR(AllowedApproachSpeed(p, 5.0), 4.0 * (-0.4 + std::sqrt(0.16 + 2.2)), 1e-12);
  // tau = 0.5: v = 2 covers 2 * 0.5 + 4 / 8 = 1.5 m, v = 4 covers 2 + 2 = 4 m past d_stop.
  p.latency = 0.5;
  EXPECT_NEAR(AllowedApproachSpeed(p, 0.6 + 1.5), 2.0, 1e-12);
  EXPECT_NEAR(AllowedApproachSpeed(p, 0.6 + 4.0), 4.0, 1e-12);
  // tau = 0: v = sqrt(2 a s); a = 2, s = 9: v = 6.
  p.latency = 0.0;
  p.deceleration = 2.0;
  p.stop_distance = 1.0;
  EXPECT_NEAR(AllowedApproachSpeed(p, 10.0), 6.0, 1e-12);
}

TEST(BrakingEnvelope, AllowedSpeedIsZeroAtAndInsideTheStopDistance) {
  const BrakingEnvelopeParams p;
  EXPECT_EQ(AllowedApproachSpeed(p, p.stop_distance), 0.0);
  EXPECT_EQ(AllowedApproachSpeed(p, 0.1), 0.0);
  EXPECT_EQ(AllowedApproachSpeed(p, -2.0), 0.0);  // already through the plane
  EXPECT_GT(AllowedApproachSpeed(p, p.stop_distance + 1e-9), 0.0);
}

TEST(BrakingEnvelope, AllowedSpeedStopsExactlyAtTheStopDistance) {
  for (double tau : {0.0, 0.1, 0.4, 1.5}) {
    for (double a : {0.5, 4.0, 12.0}) {
      BrakingEnvelopeParams p;
      p.latency = tau;
      p.deceleration = a;
      double previous = 0.0;
      for (double d = 0.6; d < 60.0; d *= 1.3) {
        const double v = AllowedApproachSpeed(p, d);
        EXPECT_NEAR(v * tau + v * v / (2 * a), d - p.stop_distance, 1e-9 * d) << tau << " " << a;
        EXPECT_GE(v, previous);  // non-decreasing in d
        previous = v;
      }
    }
  }
}

TEST(BrakingEnvelope, ASimulatedStopFromTheAllowedSpeedEndsAtTheStopDistance) {
  // Constant speed for tau, then constant deceleration a: the vehicle comes to rest at d_stop.
  const BrakingEnvelopeParams p;
  const double d0 = 8.0, v0 = AllowedApproachSpeed(p, d0), dt = 1e-5;
  double d = d0, v = v0, t = 0.0;
  while (v > 0.0) {
    d -= v * dt;
    if (t >= p.latency) v -= p.deceleration * dt;
    t += dt;
  }
  EXPECT_NEAR(d, p.stop_distance, 1e-3);
}

TEST(BrakingEnvelope, AvailableDecelerationIsTheHoveringHorizontalAccelerationCapped) {
  // T_max/m = 2 g: horizontal sqrt(3) g = 16.99 m/s^2, capped by alpha = 6, times 0.5.
  EXPECT_NEAR(AvailableDeceleration(2 * 9.81 * 2.5, 2.5, 9.81, 6.0, 0.5), 3.0, 1e-12);
  // Uncapped: T_max/m = 12.5, g = 7.5: sqrt(156.25 - 56.25) = 10.
  EXPECT_NEAR(AvailableDeceleration(25.0, 2.0, 7.5, 100.0, 0.8), 8.0, 1e-12);
  try {
    AvailableDeceleration(20.0, 2.5, 9.81, 6.0, 1.0);  // 8 m/s^2 < g
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "thrust_max / mass = 8 must be > gravity = 9.81: the vehicle cannot hover");
  }
  EXPECT_THROW(AvailableDeceleration(9.81, 1.0, 9.81, 6.0, 1.0), std::invalid_argument);  // = g
  try {
    AvailableDeceleration(50.0, 2.5, 9.81, 6.0, 1.5);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "safety_factor = 1.5: must be in (0, 1]");
  }
  EXPECT_THROW(AvailableDeceleration(50.0, 2.5, 9.81, 6.0, 0.0), std::invalid_argument);
  EXPECT_THROW(AvailableDeceleration(50.0, -2.5, 9.81, 6.0, 1.0), std::invalid_argument);
  EXPECT_THROW(AvailableDeceleration(50.0, 2.5, 9.81, 0.0, 1.0), std::invalid_argument);
}

TEST(BrakingEnvelope, MaxSafeStickSpeedIsTheAllowedSpeedAtTheSensingRange) {
  const BrakingEnvelopeParams p;
  // R = 10.6: s = 10, v = 4 (-0.4 + sqrt(0.16 + 5)) = 7.485
  EXPECT_NEAR(MaxSafeStickSpeed(p, 10.6), 4.0 * (-0.4 + std::sqrt(5.16)), 1e-12);
  EXPECT_DOUBLE_EQ(MaxSafeStickSpeed(p, 10.6), AllowedApproachSpeed(p, 10.6));
  EXPECT_EQ(MaxSafeStickSpeed(p, 0.5), 0.0);  // range inside the stop distance
  EXPECT_THROW(MaxSafeStickSpeed(p, 0.0), std::invalid_argument);
  BrakingEnvelopeParams off;
  off.enabled = false;
  EXPECT_EQ(MaxSafeStickSpeed(off, 10.0), std::numeric_limits<double>::infinity());
}

TEST(BrakingEnvelope, LimiterLeavesAwayPointingAndTangentialSticksAlone) {
  const BrakingEnvelopeParams p;
  const Plane wall = Wall(1, Eigen::Vector3d::UnitY(), 0.0);  // wall y = 0, vehicle at y > 0
  const Eigen::Vector3d p_I(0, 1.0, 0);                        // d = 1: v(d) = 0.8
  for (const Eigen::Vector3d& stick :
       {Eigen::Vector3d(0, 3, 0), Eigen::Vector3d(5, 0, -1), Eigen::Vector3d(-4, 0.5, 0),
        Eigen::Vector3d(0, 0, 0)}) {
    const StickLimit out = LimitStick(p, stick, {wall}, p_I);
    EXPECT_FALSE(out.limited);
    EXPECT_EQ(out.stick_I, stick);
  }
  // Within the envelope: also unchanged.
  const Eigen::Vector3d slow(2, -0.5, 0);
  EXPECT_EQ(LimitStick(p, slow, {wall}, p_I).stick_I, slow);
}

TEST(BrakingEnvelope, LimiterCapsTheApproachSpeedAndKeepsTheTangentialPart) {
  const BrakingEnvelopeParams p;
  const Plane wall = Wall(1, Eigen::Vector3d::UnitY(), 0.0);
  const Eigen::Vector3d p_I(3, 2.6, -1);  // d = 2.6: v = 2.708
  const StickLimit out = LimitStick(p, Eigen::Vector3d(3, -6, 0.5), {wall}, p_I);
  EXPECT_TRUE(out.limited);
  EXPECT_NEAR(Eta(out.stick_I, wall), AllowedApproachSpeed(p, 2.6), 1e-12);
  EXPECT_EQ(out.stick_I.x(), 3.0);
  EXPECT_EQ(out.stick_I.z(), 0.5);
  // Inside d_stop no approach at all is left.
  const StickLimit stop = LimitStick(p, Eigen::Vector3d(3, -6, 0), {wall}, Eigen::Vector3d(0, 0.4, 0));
  EXPECT_EQ(stop.stick_I, Eigen::Vector3d(3, 0, 0));
}

TEST(BrakingEnvelope, LimiterRespectsBothWallsOfACorner) {
  const BrakingEnvelopeParams p;
  // Inside corner x >= 0, y >= 0, and an acute wedge (40 deg between the walls).
  const std::vector<std::vector<Plane>> corners = {
      {Wall(1, Eigen::Vector3d::UnitX(), 0.0), Wall(2, Eigen::Vector3d::UnitY(), 0.0)},
      {Wall(1, Eigen::Vector3d(std::sin(0.35), std::cos(0.35), 0), 0.0),
       Wall(2, Eigen::Vector3d(std::sin(0.35), -std::cos(0.35), 0), 0.0)},
      // A 3 m corridor (opposite normals) closed by an end wall, and a floor.
      {Wall(1, Eigen::Vector3d::UnitY(), 0.0), Wall(2, -Eigen::Vector3d::UnitY(), -3.0),
       Wall(3, -Eigen::Vector3d::UnitX(), -10.0), Wall(4, -Eigen::Vector3d::UnitZ(), 0.0)}};
  const std::vector<Eigen::Vector3d> positions = {
      Eigen::Vector3d(1.5, 3.0, 0), Eigen::Vector3d(6.0, 0.3, 0), Eigen::Vector3d(8.0, 1.0, -1.5)};
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 4.0);
  for (size_t c = 0; c < corners.size(); ++c) {
    const std::vector<Plane>& planes = corners[c];
    const Eigen::Vector3d& p_I = positions[c];
    for (const Plane& plane : planes) ASSERT_GT(plane.Distance(p_I), 0.0);
    for (int trial = 0; trial < 2000; ++trial) {
      const Eigen::Vector3d stick(normal(rng), normal(rng), normal(rng));
      const StickLimit out = LimitStick(p, stick, planes, p_I);
      for (const Plane& plane : planes) {
        const double v = AllowedApproachSpeed(p, plane.Distance(p_I));
        EXPECT_LE(Eta(out.stick_I, plane), v + 1e-9) << c << " " << trial;
      }
      EXPECT_LE(out.stick_I.norm(), stick.norm() + 1e-12);  // never speeds the stick up
      if (c < 2) {
        EXPECT_NEAR(out.stick_I.z(), stick.z(), 1e-12);  // vertical walls: z kept
      }
    }
  }
  // Straight into the right-angle corner: both components capped, each to its own wall's speed.
  const Eigen::Vector3d into(-5, -5, 0);
  const StickLimit out = LimitStick(p, into, corners[0], positions[0]);
  EXPECT_NEAR(-out.stick_I.x(), AllowedApproachSpeed(p, 1.5), 1e-12);
  EXPECT_NEAR(-out.stick_I.y(), AllowedApproachSpeed(p, 3.0), 1e-12);
}

TEST(BrakingEnvelope, DisabledIsTheIdentity) {
  BrakingEnvelopeParams p;
  p.enabled = false;
  const Plane wall = Wall(1, Eigen::Vector3d::UnitX(), 0.0);
  const Eigen::Vector3d stick(-20, 1, 0);
  const StickLimit out = LimitStick(p, stick, {wall}, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_FALSE(out.limited);
  EXPECT_EQ(out.stick_I, stick);
  EXPECT_EQ(AllowedApproachSpeed(p, 0.1), std::numeric_limits<double>::infinity());
}

TEST(BrakingEnvelope, RefusesBadParametersNamingThem) {
  const auto error = [](const BrakingEnvelopeParams& p) -> std::string {
    try {
      p.Validate("mission.braking");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  BrakingEnvelopeParams p;
  EXPECT_EQ(error(p), "");
  p.deceleration = 0.0;
  EXPECT_EQ(error(p), "mission.braking.deceleration = 0: must be finite and > 0");
  p = {};
  p.latency = -0.1;
  EXPECT_EQ(error(p), "mission.braking.latency = -0.1: must be finite and >= 0");
  p = {};
  p.stop_distance = std::nan("");
  EXPECT_EQ(error(p), "mission.braking.stop_distance = nan: must be finite and >= 0");
}

}  // namespace
}  // namespace hoverguard
