// Tests of src/validation/skip_rule.h: the displacement rule's strict inequality and that no
// path it skips can reach an obstacle; the acceleration bound against the model's own
// acceleration (rigid_body_dynamics.h) at the edge of every configuration: thrust unclamped far
// beyond 2 m g, wind and drag of several g, high speed.

#include "src/validation/skip_rule.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "src/vehicle/rigid_body_dynamics.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;

TEST(CanSkipStep, SkipsOnlyWhileTheWholeChordStaysInsideTheProvenBall) {
  const Vector3d q(1, 2, 3);
  // c = 1 m proved at q: a step ending 0.9 m away (plus 0.05 m of deviation) is clear, one
  // ending exactly 1 m away is not (contact possible at equality), nor one starting too far.
  EXPECT_TRUE(CanSkipStep(1.0, q, q, q + Vector3d(0.9, 0, 0), 0.05));
  EXPECT_FALSE(CanSkipStep(1.0, q, q, q + Vector3d(0.95, 0, 0), 0.05));
  EXPECT_FALSE(CanSkipStep(1.0, q, q, q + Vector3d(0, 1.0, 0), 0.0));
  EXPECT_FALSE(CanSkipStep(1.0, q, q + Vector3d(0, 0, -1.2), q, 0.0));
  EXPECT_NEAR(ClearanceLowerBound(1.0, q, q + Vector3d(0.3, 0.4, 0)), 0.5, 1e-15);
}

TEST(CanSkipStep, NeverSkipsWithoutAPositiveClearanceAndAlwaysWithNothingAnywhere) {
  const Vector3d q = Vector3d::Zero();
  EXPECT_FALSE(CanSkipStep(0.0, q, q, q, 0.0));
  EXPECT_FALSE(CanSkipStep(-1.0, q, q, q, 0.0));
  EXPECT_FALSE(CanSkipStep(std::numeric_limits<double>::quiet_NaN(), q, q, q, 0.0));
  EXPECT_TRUE(CanSkipStep(std::numeric_limits<double>::infinity(), q, q, Vector3d(1e9, 0, 0), 1.0));
}

TEST(CanSkipStep, NoSkippedChordComesNearerAWallThanItsClearance) {
  // A wall x = 0; the proof at q is its distance minus nothing (a point vehicle). Random steps:
  // whenever the rule skips, every point of the chord (and 'deviation' around it) is clear.
  std::mt19937_64 rng(3);
  int skipped = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vector3d q(Uniform(rng, -5, -0.1), 0, 0);
    const double c = -q.x();
    const Vector3d p0 = q + Vector3d(Uniform(rng, -2, 2), Uniform(rng, -2, 2), 0);
    const Vector3d p1 = p0 + Vector3d(Uniform(rng, -0.5, 0.5), Uniform(rng, -0.5, 0.5), 0);
    const double deviation = Uniform(rng, 0, 0.1);
    if (!CanSkipStep(c, q, p0, p1, deviation)) continue;
    ++skipped;
    EXPECT_LT(std::max(p0.x(), p1.x()) + deviation, 0.0);
  }
  EXPECT_GT(skipped, 1000);
}

TEST(StepAccelerationBound, IsTheFormulaAndRefusesBadInputNamingIt) {
  AccelerationBoundModel m;
  m.mass = 2.0;
  m.gravity = 10.0;
  m.body_drag = 0.1;
  m.ram_drag = 0.5;
  // V = 3 + (|-8| / 2 + 10) 0.5 = 10; A = 14 + (0.1 100 + 0.5 10) / 2 = 21.5.
  EXPECT_NEAR(StepAccelerationBound(m, -8.0, 3.0, 0.5), 21.5, 1e-12);
  EXPECT_NEAR(ChordDeviation(8.0, 0.5), 0.25, 1e-15);
  try {
    StepAccelerationBound(m, 1.0, -1.0, 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("air_speed_start"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StepAccelerationBound(m, std::nan(""), 1.0, 0.1), std::invalid_argument);
  m.mass = 0.0;
  EXPECT_THROW(m.Validate(), std::invalid_argument);
}

TEST(StepAccelerationBound, BoundsTheModelsAccelerationOverAStepInEveryConfiguration) {
  // Limits off: thrust up to 20 m g; wind up to 40 m/s; speeds up to 60 m/s; any attitude and
  // body rate. The bound, from the step's start, holds at every RK4 sub-step of the step.
  VehicleParams vehicle;
  vehicle.limits.enabled = false;
  vehicle.aero.drag_area = 0.2;  // five times the default: drag of several g at these speeds
  const RigidBodyDynamics dynamics(vehicle);
  AccelerationBoundModel model;
  model.mass = vehicle.mass;
  model.gravity = vehicle.gravity;
  model.body_drag = 0.5 * vehicle.aero.air_density * vehicle.aero.drag_area;
  model.ram_drag = vehicle.aero.ram_drag;
  std::mt19937_64 rng(5);
  double tightest = 0.0;  // largest |x_ddot| / bound seen
  double largest = 0.0;   // largest |x_ddot| [m/s^2]
  for (int i = 0; i < 2000; ++i) {
    RigidBodyState s;
    s.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(rng, 0, M_PI),
                                                  Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), 1).normalized()));
    s.v_B = Vector3d(Uniform(rng, -35, 35), Uniform(rng, -35, 35), Uniform(rng, -35, 35));
    s.w_B = Vector3d(Uniform(rng, -6, 6), Uniform(rng, -6, 6), Uniform(rng, -3, 3));
    const Vector3d wind(Uniform(rng, -25, 25), Uniform(rng, -25, 25), Uniform(rng, -5, 5));
    ActuatorInput u;
    u.thrust = Uniform(rng, 0.0, 20.0) * vehicle.mass * vehicle.gravity;
    const double dt = 1e-3;
    const double bound = StepAccelerationBound(model, u.thrust, (s.VelocityInertial() - wind).norm(), dt);
    RigidBodyState x = s;
    for (int k = 0; k <= 10; ++k) {  // the step in tenths
      const double a = dynamics.AccelerationInertial(x, u, wind).norm();
      EXPECT_LE(a, bound) << i;
      tightest = std::max(tightest, a / bound);
      largest = std::max(largest, a);
      x = dynamics.Step(x, u, wind, dt / 10);
    }
  }
  EXPECT_GT(tightest, 0.9);  // the bound is nearly reached, not loose (0.96 measured)
  // The old rule's fixed bound, T_max / m + 2 g with T_max = 4 m g (6 g), is far exceeded.
  EXPECT_GT(largest, 6.0 * vehicle.gravity * 2.0);
}

TEST(StepRotationBound, IsTheFormulaAndRefusesBadInputNamingIt) {
  const Vector3d inertia(0.045, 0.045, 0.030);
  const Vector3d w(1.0, -2.0, 0.5), torque(0.3, 0.0, -0.4);
  const double dt = 1e-3;
  const double energy = 0.5 * (0.045 * 1.0 + 0.045 * 4.0 + 0.030 * 0.25);
  EXPECT_NEAR(StepRotationBound(inertia, w, torque, dt),
              std::sqrt(2.0 * energy / 0.030) * dt + 0.5 * dt * dt / (2.0 * 0.030), 1e-15);
  EXPECT_EQ(StepRotationBound(inertia, Vector3d::Zero(), Vector3d::Zero(), dt), 0.0);
  try {
    StepRotationBound(Vector3d(0.045, 0.0, 0.03), w, torque, dt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inertia_diagonal[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StepRotationBound(inertia, Vector3d(NAN, 0, 0), torque, dt), std::invalid_argument);
  EXPECT_THROW(StepRotationBound(inertia, w, torque, -1.0), std::invalid_argument);
}

TEST(StepRotationBound, BoundsTheAngleTheModelTurnsThroughOverAStep) {
  // Random attitudes, body rates up to 20 rad/s and torques up to 5 N m, integrated by the model
  // (eq. (4), RK4) in hundredths of the step: the angle between the body's start and every
  // later attitude of the step, summed along the path, never exceeds the bound.
  VehicleParams vehicle;
  vehicle.inertia_diagonal = Vector3d(0.045, 0.060, 0.020);  // asymmetric: gyroscopic coupling
  const RigidBodyDynamics dynamics(vehicle);
  std::mt19937_64 rng(11);
  double tightest = 0.0;
  for (int i = 0; i < 500; ++i) {
    RigidBodyState s;
    s.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(rng, 0, M_PI),
                                                  Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), 1).normalized()));
    s.w_B = Vector3d(Uniform(rng, -20, 20), Uniform(rng, -20, 20), Uniform(rng, -20, 20));
    ActuatorInput u;
    u.thrust = vehicle.mass * vehicle.gravity;
    u.torque_B = Vector3d(Uniform(rng, -5, 5), Uniform(rng, -5, 5), Uniform(rng, -5, 5));
    const double dt = 1e-2;  // ten times the missions' step: rotations of up to ~0.5 rad
    const double bound = StepRotationBound(vehicle.inertia_diagonal, s.w_B, u.torque_B, dt);
    RigidBodyState x = s;
    double path = 0.0;  // angle travelled, sub-step by sub-step
    for (int k = 0; k < 100; ++k) {
      const RigidBodyState next = dynamics.Step(x, u, Vector3d::Zero(), dt / 100);
      path += x.q_IB.angularDistance(next.q_IB);
      x = next;
      EXPECT_LE(s.q_IB.angularDistance(x.q_IB), bound) << i;
    }
    EXPECT_LE(path, bound * (1.0 + 1e-9)) << i;
    tightest = std::max(tightest, path / bound);
  }
  EXPECT_GT(tightest, 0.8);  // not loose
}

}  // namespace
}  // namespace hoverguard
