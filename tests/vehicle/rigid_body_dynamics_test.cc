// Tests of src/vehicle/rigid_body_dynamics.h against closed-form solutions of (1)-(4).

#include "src/vehicle/rigid_body_dynamics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "src/vehicle/external_force.h"

namespace hoverguard {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

VehicleParams NoDrag() {
  VehicleParams p;
  p.aero.air_density = 0.0;
  p.aero.ram_drag = 0.0;
  return p;
}

// Angle of the rotation a^-1 b (0 when the attitudes agree, insensitive to q ~ -q).
double AttitudeError(const Quaterniond& a, const Quaterniond& b) {
  return AngleAxisd(a.conjugate() * b).angle();
}

RigidBodyState Simulate(const RigidBodyDynamics& dyn, RigidBodyState s, const ActuatorInput& u,
                        const Vector3d& wind, double duration, int steps) {
  const double dt = duration / steps;
  for (int i = 0; i < steps; ++i) s = dyn.Step(s, u, wind, dt);
  return s;
}

TEST(RigidBodyDynamics, ConstructorValidatesWithVehiclePath) {
  VehicleParams p;
  p.mass = -1.0;
  try {
    RigidBodyDynamics dyn(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.mass = -1"), std::string::npos) << e.what();
  }
}

TEST(RigidBodyDynamics, FreeFallMatchesClosedForm) {
  const RigidBodyDynamics dyn(NoDrag());
  RigidBodyState s0;
  s0.p_I = Vector3d(-11.0, 2.0, -30.0);
  s0.q_IB = Quaterniond(AngleAxisd(0.4, Vector3d(1.0, 2.0, -0.5).normalized()));
  s0.v_B = Vector3d(1.5, -0.5, 2.0);
  const double T = 2.0;
  const RigidBodyState s = Simulate(dyn, s0, ActuatorInput{}, Vector3d::Zero(), T, 200);
  const Vector3d g_e3(0.0, 0.0, 9.81);
  const Vector3d v0_I = s0.q_IB * s0.v_B;
  const Vector3d p_expected = s0.p_I + v0_I * T + 0.5 * T * T * g_e3;
  EXPECT_LE((s.p_I - p_expected).norm(), 1e-9) << s.p_I.transpose() << " vs "
                                                << p_expected.transpose();
  EXPECT_LE((s.VelocityInertial() - (v0_I + T * g_e3)).norm(), 1e-9);
  EXPECT_LE(AttitudeError(s.q_IB, s0.q_IB), 1e-12);
  EXPECT_LE(s.w_B.norm(), 1e-15);
}

TEST(RigidBodyDynamics, HoverThrustAtIdentityIsAnEquilibrium) {
  VehicleParams p;  // default drag: zero at rest, so it does not matter
  const RigidBodyDynamics dyn(p);
  RigidBodyState s0;
  s0.p_I = Vector3d(3.0, -4.0, -10.0);
  ActuatorInput u;
  u.thrust = p.mass * p.gravity;
  RigidBodyState s = s0;
  for (int i = 0; i < 1000; ++i) s = dyn.Step(s, u, Vector3d::Zero(), 0.01);  // 10 s
  EXPECT_LE((s.p_I - s0.p_I).norm(), 1e-12);
  EXPECT_LE(s.v_B.norm(), 1e-12);
  EXPECT_LE((s.q_IB.coeffs() - s0.q_IB.coeffs()).norm(), 1e-12);
  EXPECT_LE(s.w_B.norm(), 1e-12);
}

TEST(RigidBodyDynamics, HoverAccelerationIsZeroAndOffHoverMatchesNewton) {
  const VehicleParams p = NoDrag();
  const RigidBodyDynamics dyn(p);
  RigidBodyState s;
  ActuatorInput u;
  u.thrust = p.mass * p.gravity;
  EXPECT_LE(dyn.AccelerationInertial(s, u, Vector3d::Zero()).norm(), 1e-12);
  u.thrust = 2.0 * p.mass * p.gravity;  // climbs (NED: -e3) at g
  const Vector3d a = dyn.AccelerationInertial(s, u, Vector3d::Zero());
  EXPECT_LE((a - Vector3d(0.0, 0.0, -9.81)).norm(), 1e-12);
}

TEST(RigidBodyDynamics, AccelerationInertialEqualsThrustPlusExternalForceOverMass) {
  const VehicleParams p;  // with drag
  const RigidBodyDynamics dyn(p);
  RigidBodyState s;
  s.q_IB = Quaterniond(AngleAxisd(0.6, Vector3d(0.3, -1.0, 0.2).normalized()));
  s.v_B = Vector3d(4.0, -1.0, 0.5);
  s.w_B = Vector3d(0.2, -0.1, 0.3);
  ActuatorInput u;
  u.thrust = 17.0;
  const Vector3d wind(2.0, 1.0, -0.3);
  const Vector3d F_e = ExternalForce(p, s.q_IB, s.q_IB * s.v_B, wind);
  const Vector3d expected = (-17.0 * (s.q_IB * Vector3d::UnitZ()) + F_e) / p.mass;
  EXPECT_LE((dyn.AccelerationInertial(s, u, wind) - expected).norm(), 1e-12);
}

TEST(RigidBodyDynamics, StepIsConsistentWithAccelerationInertial) {
  // The central difference of R v over +/- h equals x_ddot to O(h^2).
  const VehicleParams p;
  const RigidBodyDynamics dyn(p);
  RigidBodyState s;
  s.q_IB = Quaterniond(AngleAxisd(0.5, Vector3d(1.0, 1.0, 0.0).normalized()));
  s.v_B = Vector3d(3.0, 2.0, -1.0);
  s.w_B = Vector3d(0.5, -0.3, 0.8);
  ActuatorInput u;
  u.thrust = 20.0;
  u.torque_B = Vector3d(0.01, -0.02, 0.005);
  const Vector3d wind(1.0, 0.0, 0.0);
  const double h = 1e-4;
  const Vector3d fd = (dyn.Step(s, u, wind, h).VelocityInertial() -
                       dyn.Step(s, u, wind, -h).VelocityInertial()) / (2.0 * h);
  const Vector3d a = dyn.AccelerationInertial(s, u, wind);
  EXPECT_LE((fd - a).norm(), 1e-6 * a.norm()) << fd.transpose() << " vs " << a.transpose();
  const Vector3d p_fd = (dyn.Step(s, u, wind, h).p_I - dyn.Step(s, u, wind, -h).p_I) / (2.0 * h);
  EXPECT_LE((p_fd - s.VelocityInertial()).norm(), 1e-6);
}

TEST(RigidBodyDynamics, TorqueFreeSpinAboutPrincipalAxisIsClosedFormRotation) {
  const RigidBodyDynamics dyn(NoDrag());
  for (int axis = 0; axis < 3; ++axis) {
    const double rate = 1.7;
    RigidBodyState s0;
    s0.w_B = rate * Vector3d::Unit(axis);
    const double T = 3.0;
    const RigidBodyState s = Simulate(dyn, s0, ActuatorInput{}, Vector3d::Zero(), T, 3000);
    const Quaterniond expected(AngleAxisd(rate * T, Vector3d::Unit(axis)));
    EXPECT_LE(AttitudeError(s.q_IB, expected), 1e-10) << "axis " << axis;
    EXPECT_LE((s.w_B - s0.w_B).norm(), 1e-12) << "axis " << axis;
  }
}

TEST(RigidBodyDynamics, QuaternionStaysUnitAfterManySteps) {
  VehicleParams p = NoDrag();
  p.inertia_diagonal = Vector3d(0.045, 0.06, 0.03);  // asymmetric: tumbling
  const RigidBodyDynamics dyn(p);
  RigidBodyState s;
  s.w_B = Vector3d(0.3, 2.0, 0.4);
  for (int i = 0; i < 100000; ++i) s = dyn.Step(s, ActuatorInput{}, Vector3d::Zero(), 1e-3);
  EXPECT_NEAR(s.q_IB.norm(), 1.0, 1e-12);
}

TEST(RigidBodyDynamics, TorqueAboutOneAxisGivesAngularAccelerationGammaOverI) {
  const VehicleParams p = NoDrag();
  const RigidBodyDynamics dyn(p);
  for (int axis = 0; axis < 3; ++axis) {
    ActuatorInput u;
    u.torque_B = 0.05 * Vector3d::Unit(axis);
    const double I = p.inertia_diagonal[axis];
    const double T = 0.8;
    const RigidBodyState s = Simulate(dyn, RigidBodyState{}, u, Vector3d::Zero(), T, 80);
    // w stays along the axis (no gyroscopic coupling), so w = (Gamma/I) t, angle = Gamma t^2 / 2I.
    EXPECT_LE((s.w_B - (0.05 / I) * T * Vector3d::Unit(axis)).norm(), 1e-12) << "axis " << axis;
    const Quaterniond expected(AngleAxisd(0.05 * T * T / (2.0 * I), Vector3d::Unit(axis)));
    EXPECT_LE(AttitudeError(s.q_IB, expected), 1e-9) << "axis " << axis;
  }
}

TEST(RigidBodyDynamics, AxisymmetricTorqueFreePrecessionMatchesEulerSolution) {
  // I1 = I2 = 0.045, I3 = 0.03: w3 constant, (w1, w2) rotate at lambda = (I1 - I3) w3 / I1.
  const VehicleParams p = NoDrag();
  const RigidBodyDynamics dyn(p);
  RigidBodyState s0;
  s0.w_B = Vector3d(0.5, -0.2, 3.0);
  const double T = 2.0;
  const RigidBodyState s = Simulate(dyn, s0, ActuatorInput{}, Vector3d::Zero(), T, 2000);
  const double lambda = (0.045 - 0.030) * 3.0 / 0.045;  // 1 rad/s
  const double c = std::cos(lambda * T), sn = std::sin(lambda * T);
  const Vector3d expected(0.5 * c + (-0.2) * sn, -0.2 * c - 0.5 * sn, 3.0);
  EXPECT_LE((s.w_B - expected).norm(), 1e-10) << s.w_B.transpose() << " vs "
                                               << expected.transpose();
}

TEST(RigidBodyDynamics, TorqueFreeTumblingConservesInertialAngularMomentumAndEnergy) {
  VehicleParams p = NoDrag();
  p.inertia_diagonal = Vector3d(0.045, 0.06, 0.03);
  const RigidBodyDynamics dyn(p);
  const Vector3d& I = p.inertia_diagonal;
  RigidBodyState s;
  s.w_B = Vector3d(0.3, 2.0, 0.4);  // near the unstable intermediate axis
  const Vector3d L0 = s.q_IB * I.cwiseProduct(s.w_B);
  const double E0 = 0.5 * s.w_B.dot(I.cwiseProduct(s.w_B));
  for (int i = 0; i < 5000; ++i) s = dyn.Step(s, ActuatorInput{}, Vector3d::Zero(), 1e-3);
  const Vector3d L = s.q_IB * I.cwiseProduct(s.w_B);
  const double E = 0.5 * s.w_B.dot(I.cwiseProduct(s.w_B));
  EXPECT_LE((L - L0).norm(), 1e-9 * L0.norm());
  EXPECT_NEAR(E, E0, 1e-9 * E0);
  // The motion is not trivial: the body rate has changed substantially.
  EXPECT_GT((s.w_B - Vector3d(0.3, 2.0, 0.4)).norm(), 0.1);
}

// Constant roll rate w = omega e1 (principal axis, torque free) with constant thrust T:
// b3 = (0, -sin wt, cos wt) and x(t) = p0 + v0 t + g t^2/2 e3
//   - (T/m) (0, (sin wt - wt)/w^2, (1 - cos wt)/w^2).
Vector3d RollingThrustPosition(double t, double omega, double thrust, double mass,
                               const Vector3d& p0, const Vector3d& v0) {
  const double a = thrust / mass;
  return p0 + v0 * t + Vector3d(0.0, 0.0, 0.5 * 9.81 * t * t) -
         a * Vector3d(0.0, (std::sin(omega * t) - omega * t) / (omega * omega),
                      (1.0 - std::cos(omega * t)) / (omega * omega));
}

TEST(RigidBodyDynamics, RotatingThrustMatchesClosedFormTrajectory) {
  const VehicleParams p = NoDrag();
  const RigidBodyDynamics dyn(p);
  const double omega = 2.0, thrust = 30.0, T = 3.0;
  RigidBodyState s0;
  s0.p_I = Vector3d(1.0, 2.0, -5.0);
  s0.v_B = Vector3d(0.5, 1.0, -1.0);
  s0.w_B = Vector3d(omega, 0.0, 0.0);
  ActuatorInput u;
  u.thrust = thrust;
  const RigidBodyState s = Simulate(dyn, s0, u, Vector3d::Zero(), T, 3000);
  const Vector3d expected = RollingThrustPosition(T, omega, thrust, p.mass, s0.p_I, s0.v_B);
  EXPECT_LE((s.p_I - expected).norm(), 1e-9) << s.p_I.transpose() << " vs "
                                              << expected.transpose();
}

TEST(RigidBodyDynamics, Rk4ConvergesWithFourthOrderOnRotatingThrustCase) {
  const VehicleParams p = NoDrag();
  const RigidBodyDynamics dyn(p);
  const double omega = 3.0, thrust = 30.0, T = 2.0;
  RigidBodyState s0;
  s0.v_B = Vector3d(0.5, 1.0, -1.0);
  s0.w_B = Vector3d(omega, 0.0, 0.0);
  ActuatorInput u;
  u.thrust = thrust;
  const Vector3d exact = RollingThrustPosition(T, omega, thrust, p.mass, s0.p_I, s0.v_B);
  double previous = 0.0;
  for (int steps : {20, 40, 80}) {
    const double err = (Simulate(dyn, s0, u, Vector3d::Zero(), T, steps).p_I - exact).norm();
    if (steps > 20) {
      const double ratio = previous / err;
      EXPECT_GT(ratio, 12.0) << "steps " << steps << " err " << err;
      EXPECT_LT(ratio, 20.0) << "steps " << steps << " err " << err;
    }
    previous = err;
  }
}

TEST(RigidBodyDynamics, Rk4ConvergesWithFourthOrderOnGeneralMotionWithDragAndWind) {
  VehicleParams p;  // drag on
  p.inertia_diagonal = Vector3d(0.045, 0.06, 0.03);
  const RigidBodyDynamics dyn(p);
  RigidBodyState s0;
  s0.q_IB = Quaterniond(AngleAxisd(0.3, Vector3d(1.0, -1.0, 2.0).normalized()));
  s0.v_B = Vector3d(6.0, -2.0, 1.0);
  s0.w_B = Vector3d(0.8, 1.5, -0.6);
  ActuatorInput u;
  u.thrust = 22.0;
  u.torque_B = Vector3d(0.01, -0.015, 0.004);
  const Vector3d wind(3.0, -1.0, 0.0);
  const double T = 2.0;
  const RigidBodyState ref = Simulate(dyn, s0, u, wind, T, 2560);
  auto error = [&](int steps) {
    const RigidBodyState s = Simulate(dyn, s0, u, wind, T, steps);
    return (s.p_I - ref.p_I).norm() + (s.v_B - ref.v_B).norm() + (s.w_B - ref.w_B).norm() +
           AttitudeError(s.q_IB, ref.q_IB);
  };
  const double e1 = error(40), e2 = error(80), e3 = error(160);
  EXPECT_GT(e1 / e2, 12.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 20.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 12.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 20.0) << e2 << " " << e3;
}

TEST(RigidBodyDynamics, QuadraticDragGivesClosedFormHorizontalDeceleration) {
  // Level, no ram drag, hover thrust cancels gravity, initial horizontal speed v0:
  // m v' = -k v^2 with k = rho CdA / 2 => v(t) = v0 / (1 + k v0 t / m).
  VehicleParams p;
  p.aero.ram_drag = 0.0;
  const RigidBodyDynamics dyn(p);
  RigidBodyState s0;
  s0.v_B = Vector3d(10.0, 0.0, 0.0);
  ActuatorInput u;
  u.thrust = p.mass * p.gravity;
  const double T = 5.0;
  const RigidBodyState s = Simulate(dyn, s0, u, Vector3d::Zero(), T, 2000);
  const double k = 0.5 * 1.225 * 0.04;
  const double v_expected = 10.0 / (1.0 + k * 10.0 * T / p.mass);
  const double x_expected = (p.mass / k) * std::log(1.0 + k * 10.0 * T / p.mass);
  EXPECT_NEAR(s.v_B.x(), v_expected, 1e-9);
  EXPECT_NEAR(s.p_I.x(), x_expected, 1e-9);
  EXPECT_NEAR(s.p_I.z(), 0.0, 1e-12);
}

}  // namespace
}  // namespace hoverguard
