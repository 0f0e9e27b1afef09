#include "control/velocity_controller.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace hoverguard {
namespace {

constexpr double kMass = 2.5, kG = 9.81;

VelocityControllerInput Hover() {
  VelocityControllerInput in;
  in.F_e_I = kMass * kG * Eigen::Vector3d::UnitZ();
  return in;
}

TEST(VelocityController, HoverNeedsWeightAndNoRotation) {
  const VelocityController controller({});
  const VelocityControllerOutput out = controller.Compute({}, Hover());
  EXPECT_DOUBLE_EQ(out.thrust, kMass * kG);
  EXPECT_EQ(out.omega_d_B, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(out.theta_tilde, 0.0);
  EXPECT_FALSE(out.gamma_guard_active);
}

TEST(VelocityController, ThrustFollowsFirstLineOfEquation8) {
  const VelocityControllerParams params;
  const VelocityController controller(params);
  VelocityControllerInput in = Hover();
  in.xdot_I = Eigen::Vector3d(0, 0, 0.4);  // sinking: v~_3 = 0.4
  const VelocityControllerOutput out = controller.Compute({}, in);
  EXPECT_NEAR(out.thrust, kMass * (kG + kG * params.k1 * 0.4), 1e-12);
  // A lateral velocity error tilts the thrust against it: v~_1 > 0 gives w_2 > 0 (pitch back).
  // With I_v = 0, gamma_dot = h(0) (x_dot - x_dot_r) = beta v~ adds the feed-forward term.
  in.xdot_I = Eigen::Vector3d(1.0, -0.5, 0.0);
  const VelocityControllerOutput tilt = controller.Compute({}, in);
  EXPECT_NEAR(tilt.omega_d_B.y(), kG * params.k2 * 1.0 + params.beta * 1.0 / kG, 1e-12);
  EXPECT_NEAR(tilt.omega_d_B.x(), kG * params.k2 * 0.5 + params.beta * 0.5 / kG, 1e-12);
}

TEST(VelocityController, AttitudeTermAlignsThrustAxisWithGamma) {
  // Rolled by 0.3 rad about e1 at hover: gamma_bar_2 = -g sin(0.3)... w_1 drives it back.
  const VelocityControllerParams params;
  const VelocityController controller(params);
  VelocityControllerInput in = Hover();
  in.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const VelocityControllerOutput out = controller.Compute({}, in);
  const Eigen::Vector3d gamma_bar = in.q_IB.conjugate() * Eigen::Vector3d(0, 0, kG);
  const double expected =
      -params.k3 * kG * gamma_bar.y() / std::pow(kG + gamma_bar.z(), 2);
  EXPECT_NEAR(out.omega_d_B.x(), expected, 1e-12);
  EXPECT_LT(out.omega_d_B.x(), 0.0);  // rolls back toward level
  EXPECT_NEAR(out.theta_tilde, 0.3, 1e-12);
}

TEST(VelocityController, FeedForwardRotatesThrustAxisWithGamma) {
  // gamma_dot across the thrust axis: w_2 = <R e1, gamma_dot>/|gamma|, w_1 = -<R e2, gamma_dot>/|gamma|
  const VelocityController controller({});
  VelocityControllerInput in = Hover();
  in.F_e_dot_I = kMass * Eigen::Vector3d(0.7, -0.2, 0.0);
  const VelocityControllerOutput out = controller.Compute({}, in);
  EXPECT_NEAR(out.omega_d_B.y(), 0.7 / kG, 1e-12);
  EXPECT_NEAR(out.omega_d_B.x(), 0.2 / kG, 1e-12);
}

TEST(VelocityController, GammaDotIsTheExactDerivativeOfGamma) {
  // Along a trajectory where F_e, the reference and I_v all vary, gamma_dot_I must equal the
  // central difference of gamma_I (I_v advanced with its own derivative x_dot - x_dot_r).
  const VelocityController controller({});
  auto input_at = [](double t) {
    VelocityControllerInput in;
    in.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * t, Eigen::Vector3d(1, 2, 3).normalized()));
    in.xdot_I = Eigen::Vector3d(std::sin(t), 0.5 * t, -0.3);
    in.F_e_I = Eigen::Vector3d(1.0 * t, -0.5 * t * t, kMass * kG);
    in.F_e_dot_I = Eigen::Vector3d(1.0, -1.0 * t, 0.0);
    in.reference.xdot = Eigen::Vector3d(2.0 * std::cos(t), 0.0, 0.1 * t);
    in.reference.xddot = Eigen::Vector3d(-2.0 * std::sin(t), 0.0, 0.1);
    in.reference.x3 = Eigen::Vector3d(-2.0 * std::cos(t), 0.0, 0.0);
    return in;
  };
  auto I_v_at = [](double t) {  // integral of x_dot - x_dot_r from I_0 = (3, -4, 2)
    return Eigen::Vector3d(3.0 + (1 - std::cos(t)) - 2.0 * std::sin(t), -4.0 + 0.25 * t * t,
                           2.0 - 0.3 * t - 0.05 * t * t);
  };
  const double t = 0.8, h = 1e-5;
  const auto gamma = [&](double s) {
    return controller.Compute({I_v_at(s)}, input_at(s)).gamma_I;
  };
  const VelocityControllerOutput out = controller.Compute({I_v_at(t)}, input_at(t));
  const Eigen::Vector3d numeric = (gamma(t + h) - gamma(t - h)) / (2 * h);
  EXPECT_LT((out.gamma_dot_I - numeric).norm(), 1e-6 * (1 + numeric.norm()));
  EXPECT_LT((out.I_v_dot - (input_at(t).xdot_I - input_at(t).reference.xdot)).norm(), 1e-15);
}

TEST(VelocityController, SaturationFunctionSatisfiesItsBounds) {
  // |h(s^2) s| < alpha and 0 < d/ds (h(s^2) s) <= beta (Section II-B).
  const VelocityControllerParams params;
  const VelocityController controller(params);
  for (double s = -1e4; s <= 1e4; s += 0.37) {
    const double value = controller.H(s * s) * s;
    const double slope = controller.H(s * s) + 2 * s * s * controller.HPrime(s * s);
    EXPECT_LT(std::abs(value), params.alpha);
    EXPECT_GT(slope, 0.0);
    EXPECT_LE(slope, params.beta + 1e-12);
  }
  const double s = 2.0, h = 1e-6;
  EXPECT_NEAR(controller.HPrime(s), (controller.H(s + h) - controller.H(s - h)) / (2 * h), 1e-9);
}

TEST(VelocityController, VanishingGammaIsGuardedNotNaN) {
  // Commanded free fall: F_e/m = x_ddot_r, so gamma = 0 (assumption ii) violated).
  const VelocityControllerParams params;
  const VelocityController controller(params);
  VelocityControllerInput in = Hover();
  in.reference.xddot = in.F_e_I / kMass;
  in.F_e_dot_I = Eigen::Vector3d(1, 2, 3);
  const VelocityControllerOutput out = controller.Compute({}, in);
  EXPECT_TRUE(out.gamma_guard_active);
  EXPECT_NEAR(out.gamma_I.norm(), params.gamma_min, 1e-15);
  EXPECT_TRUE(out.omega_d_B.allFinite());
  EXPECT_TRUE(std::isfinite(out.thrust));
  // The guard keeps the current thrust axis: gamma along R e3 gives zero attitude error.
  EXPECT_NEAR(out.theta_tilde, 0.0, 1e-12);

  // A small but non-zero gamma keeps its direction.
  in.reference.xddot = in.F_e_I / kMass - Eigen::Vector3d(0.1, 0.0, 0.0);
  const VelocityControllerOutput small = controller.Compute({}, in);
  EXPECT_TRUE(small.gamma_guard_active);
  EXPECT_LT((small.gamma_I - Eigen::Vector3d(params.gamma_min, 0, 0)).norm(), 1e-12);
}

TEST(VelocityController, InvertedVehicleIsGuardedNotNaN) {
  const VelocityController controller({});
  VelocityControllerInput in = Hover();
  in.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const VelocityControllerOutput out = controller.Compute({}, in);
  EXPECT_TRUE(out.attitude_guard_active);
  EXPECT_TRUE(out.omega_d_B.allFinite());
  EXPECT_NEAR(out.theta_tilde, M_PI, 1e-9);
}

TEST(VelocityController, IntegratorStepsWithVelocityError) {
  VelocityControllerOutput out;
  out.I_v_dot = Eigen::Vector3d(1, -2, 0.5);
  const VelocityControllerState next = VelocityController::Step({Eigen::Vector3d(1, 1, 1)}, out, 0.1);
  EXPECT_LT((next.I_v - Eigen::Vector3d(1.1, 0.8, 1.05)).norm(), 1e-15);
}

TEST(VelocityController, RefusesBadGainsNamingThem) {
  VelocityControllerParams params;
  params.k2 = -0.078;
  try {
    VelocityController controller(params);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "controller.k2 = -0.078: must be finite and > 0");
  }
  params = {};
  params.alpha = std::nan("");
  EXPECT_THROW(VelocityController{params}, std::invalid_argument);
  params = {};
  params.omega_d3 = INFINITY;
  EXPECT_THROW(VelocityController{params}, std::invalid_argument);
  params = {};
  params.mass = 0.0;
  EXPECT_THROW(VelocityController{params}, std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
