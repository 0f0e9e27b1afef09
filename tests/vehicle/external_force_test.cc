// Tests of src/vehicle/external_force.h: F_e = m g e3 + quadratic body drag + duct ram drag,
// and its exact time derivative ExternalForceRate.

#include "src/vehicle/external_force.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace hoverguard {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

void ExpectVectorNear(const Vector3d& actual, const Vector3d& expected, double tol) {
  EXPECT_LE((actual - expected).norm(), tol) << "actual   " << actual.transpose()
                                             << "\nexpected " << expected.transpose();
}

Vector3d Gravity(const VehicleParams& p) { return Vector3d(0.0, 0.0, p.mass * p.gravity); }

Quaterniond TiltedAttitude() {
  return Quaterniond(AngleAxisd(0.7, Vector3d::UnitZ()) * AngleAxisd(-0.4, Vector3d::UnitY()) *
                     AngleAxisd(0.3, Vector3d::UnitX()));
}

TEST(ExternalForce, AtRestInStillAirIsWeightAlongPlusE3) {
  const VehicleParams p;
  const Vector3d F = ExternalForce(p, TiltedAttitude(), Vector3d::Zero(), Vector3d::Zero());
  ExpectVectorNear(F, Vector3d(0.0, 0.0, 2.5 * 9.81), 1e-12);
}

TEST(ExternalForce, ZeroDensityLeavesGravityPlusRamDragOnly) {
  VehicleParams p;
  p.aero.air_density = 0.0;
  const Quaterniond q = Quaterniond::Identity();  // b3 = e3
  const Vector3d xdot(4.0, -3.0, 7.0);
  // Only the component across e3, (4, -3, 0), is opposed by ram drag.
  const Vector3d expected = Gravity(p) - p.aero.ram_drag * Vector3d(4.0, -3.0, 0.0);
  ExpectVectorNear(ExternalForce(p, q, xdot, Vector3d::Zero()), expected, 1e-12);
}

TEST(ExternalForce, ZeroDensityAndZeroRamDragIsGravityOnly) {
  VehicleParams p;
  p.aero.air_density = 0.0;
  p.aero.ram_drag = 0.0;
  const Vector3d F =
      ExternalForce(p, TiltedAttitude(), Vector3d(12.0, -30.0, 5.0), Vector3d(-3.0, 1.0, 0.0));
  ExpectVectorNear(F, Gravity(p), 1e-12);
}

TEST(ExternalForce, QuadraticDragHasMagnitudeHalfRhoCdAVSquaredOpposingAirVelocity) {
  VehicleParams p;
  p.aero.ram_drag = 0.0;
  const Vector3d xdot(3.0, -4.0, 12.0);  // |v| = 13
  const Vector3d drag = ExternalForce(p, TiltedAttitude(), xdot, Vector3d::Zero()) - Gravity(p);
  const double expected_magnitude = 0.5 * 1.225 * 0.04 * 13.0 * 13.0;  // 4.1405 N
  EXPECT_NEAR(drag.norm(), expected_magnitude, 1e-12);
  ExpectVectorNear(drag, -expected_magnitude * xdot / 13.0, 1e-12);
}

TEST(ExternalForce, QuadraticDragScalesWithSpeedSquared) {
  VehicleParams p;
  p.aero.ram_drag = 0.0;
  const Vector3d dir = Vector3d(1.0, 2.0, -2.0) / 3.0;
  const double d1 = (ExternalForce(p, TiltedAttitude(), 5.0 * dir, Vector3d::Zero()) - Gravity(p)).norm();
  const double d2 = (ExternalForce(p, TiltedAttitude(), 10.0 * dir, Vector3d::Zero()) - Gravity(p)).norm();
  EXPECT_NEAR(d2 / d1, 4.0, 1e-12);
}

TEST(ExternalForce, RamDragIsZeroForAirflowAlongTheDuctAxis) {
  VehicleParams p;
  p.aero.air_density = 0.0;  // isolate ram drag
  const Quaterniond q = TiltedAttitude();
  const Vector3d b3 = q * Vector3d::UnitZ();
  const Vector3d F = ExternalForce(p, q, 6.0 * b3, Vector3d::Zero());
  ExpectVectorNear(F, Gravity(p), 1e-12);
}

TEST(ExternalForce, RamDragOpposesTheAirflowAcrossTheDuctAxis) {
  VehicleParams p;
  p.aero.air_density = 0.0;
  const Quaterniond q = TiltedAttitude();
  const Vector3d b1 = q * Vector3d::UnitX();
  const Vector3d b2 = q * Vector3d::UnitY();
  const Vector3d b3 = q * Vector3d::UnitZ();
  const Vector3d across = 2.0 * b1 - 1.5 * b2;
  const Vector3d xdot = across + 9.0 * b3;
  const Vector3d F = ExternalForce(p, q, xdot, Vector3d::Zero());
  ExpectVectorNear(F, Gravity(p) - 0.3 * across, 1e-12);
}

TEST(ExternalForce, FullModelIsSumOfTheTwoDragTerms) {
  const VehicleParams p;
  const Quaterniond q = Quaterniond::Identity();
  const Vector3d xdot(0.0, 2.0, 0.0);  // across e3, |v| = 2
  // body drag -0.5*1.225*0.04*2*(0,2,0) = (0,-0.098,0); ram drag -0.3*(0,2,0) = (0,-0.6,0).
  const Vector3d expected = Gravity(p) + Vector3d(0.0, -0.098 - 0.6, 0.0);
  ExpectVectorNear(ExternalForce(p, q, xdot, Vector3d::Zero()), expected, 1e-12);
}

TEST(ExternalForce, WindEqualToVelocityGivesNoDrag) {
  const VehicleParams p;
  const Vector3d v(7.0, -2.0, 1.5);
  ExpectVectorNear(ExternalForce(p, TiltedAttitude(), v, v), Gravity(p), 1e-12);
}

TEST(ExternalForce, DependsOnlyOnAirRelativeVelocity) {
  const VehicleParams p;
  const Quaterniond q = TiltedAttitude();
  const Vector3d wind(3.0, -1.0, 0.5);
  const Vector3d v_air(-2.0, 4.0, 1.0);
  ExpectVectorNear(ExternalForce(p, q, v_air + wind, wind),
                   ExternalForce(p, q, v_air, Vector3d::Zero()), 1e-12);
  // A hovering vehicle in a wind is pushed downwind.
  const Vector3d F = ExternalForce(p, Quaterniond::Identity(), Vector3d::Zero(), Vector3d(5.0, 0, 0));
  EXPECT_GT(F.x(), 0.0);
  EXPECT_NEAR(F.x(), 0.5 * 1.225 * 0.04 * 25.0 + 0.3 * 5.0, 1e-12);
}

// A smooth trajectory: q(t) = Rz(alpha(t)) Rx(beta(t)), so w_B = alpha' Rx^T e3 + beta' e1.
struct TrajectoryPoint {
  Quaterniond q;
  Vector3d w_B, xdot, xddot;
};

TrajectoryPoint Trajectory(double t) {
  const double alpha = 0.5 * t + 0.3 * std::sin(2.0 * t), alpha_dot = 0.5 + 0.6 * std::cos(2.0 * t);
  const double beta = 0.8 * std::sin(1.3 * t), beta_dot = 0.8 * 1.3 * std::cos(1.3 * t);
  const AngleAxisd Rx(beta, Vector3d::UnitX());
  TrajectoryPoint pt;
  pt.q = Quaterniond(AngleAxisd(alpha, Vector3d::UnitZ()) * Rx);
  pt.w_B = alpha_dot * (Rx.toRotationMatrix().transpose() * Vector3d::UnitZ()) +
           beta_dot * Vector3d::UnitX();
  pt.xdot = Vector3d(2.0 + 3.0 * std::sin(t), 4.0 * std::cos(2.0 * t), 0.5 * t * t - 1.0);
  pt.xddot = Vector3d(3.0 * std::cos(t), -8.0 * std::sin(2.0 * t), t);
  return pt;
}

TEST(ExternalForceRate, MatchesCentralFiniteDifferenceAlongSmoothTrajectory) {
  const VehicleParams p;
  const Vector3d wind(1.0, -0.5, 0.2);
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 1.1, 2.5, 4.2}) {
    const TrajectoryPoint pt = Trajectory(t), plus = Trajectory(t + h), minus = Trajectory(t - h);
    const Vector3d fd = (ExternalForce(p, plus.q, plus.xdot, wind) -
                         ExternalForce(p, minus.q, minus.xdot, wind)) / (2.0 * h);
    const Vector3d rate = ExternalForceRate(p, pt.q, pt.w_B, pt.xdot, pt.xddot, wind);
    ASSERT_GT(fd.norm(), 0.1) << "degenerate test point t=" << t;
    EXPECT_LE((rate - fd).norm(), 1e-6 * fd.norm()) << "t=" << t << "\nrate " << rate.transpose()
                                                     << "\nfd   " << fd.transpose();
  }
}

TEST(ExternalForceRate, RamTermAloneMatchesFiniteDifferenceWithRotationOnly) {
  // Constant air velocity, rotating duct: the whole rate comes from b3_dot = R [w]x e3.
  VehicleParams p;
  p.aero.air_density = 0.0;
  const Vector3d xdot(3.0, 1.0, -2.0);
  const double h = 1e-5, t = 0.9;
  const TrajectoryPoint pt = Trajectory(t), plus = Trajectory(t + h), minus = Trajectory(t - h);
  const Vector3d fd = (ExternalForce(p, plus.q, xdot, Vector3d::Zero()) -
                       ExternalForce(p, minus.q, xdot, Vector3d::Zero())) / (2.0 * h);
  const Vector3d rate =
      ExternalForceRate(p, pt.q, pt.w_B, xdot, Vector3d::Zero(), Vector3d::Zero());
  ASSERT_GT(fd.norm(), 0.1);
  EXPECT_LE((rate - fd).norm(), 1e-6 * fd.norm());
}

TEST(ExternalForceRate, AtZeroAirspeedBodyDragRateVanishes) {
  // |v| v has zero derivative at v = 0; only the ram term -k (a - <a,b3> b3) remains.
  const VehicleParams p;
  const Quaterniond q = Quaterniond::Identity();
  const Vector3d a(1.0, -2.0, 3.0);
  const Vector3d rate = ExternalForceRate(p, q, Vector3d(0.4, -0.2, 1.0), Vector3d::Zero(), a,
                                          Vector3d::Zero());
  ExpectVectorNear(rate, -0.3 * Vector3d(1.0, -2.0, 0.0), 1e-12);
}

TEST(ExternalForceRate, ZeroForSteadyFlightAtConstantAttitude) {
  const VehicleParams p;
  const Vector3d rate = ExternalForceRate(p, TiltedAttitude(), Vector3d::Zero(),
                                          Vector3d(5.0, -1.0, 2.0), Vector3d::Zero(),
                                          Vector3d(1.0, 1.0, 0.0));
  ExpectVectorNear(rate, Vector3d::Zero(), 1e-15);
}

}  // namespace
}  // namespace hoverguard
