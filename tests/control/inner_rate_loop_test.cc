// Tests of control/inner_rate_loop.h: Gamma = [w]x I w_d - I K_w (w - w_d), closed on (4).

#include "control/inner_rate_loop.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace hoverguard {
namespace {

using Eigen::Vector3d;

void ExpectVectorNear(const Vector3d& actual, const Vector3d& expected, double tol) {
  EXPECT_LE((actual - expected).norm(), tol) << "actual   " << actual.transpose()
                                             << "\nexpected " << expected.transpose();
}

// Closes the loop continuously on I w_dot = -w x I w + Gamma(w, w_d) (the plant inertia equals
// the loop's model) with RK4 over `steps` steps of dt; Gamma is re-evaluated at every stage.
Vector3d CloseLoop(const InnerRateLoop& loop, const Vector3d& I, Vector3d w, const Vector3d& w_d,
                   double dt, int steps) {
  auto f = [&](const Vector3d& x) -> Vector3d {
    return (-x.cross(I.cwiseProduct(x)) + loop.Compute(x, w_d)).cwiseQuotient(I);
  };
  for (int i = 0; i < steps; ++i) {
    const Vector3d k1 = f(w), k2 = f(w + 0.5 * dt * k1), k3 = f(w + 0.5 * dt * k2),
                   k4 = f(w + dt * k3);
    w += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return w;
}

std::string ValidationMessage(const InnerRateLoopParams& p) {
  try {
    InnerRateLoop loop(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(InnerRateLoop, DefaultsArePaperGainsAndAssumedInertia) {
  const InnerRateLoopParams p;
  EXPECT_EQ(p.k_omega, Vector3d(20.0, 20.0, 20.0));
  EXPECT_EQ(p.inertia_diagonal, Vector3d(0.045, 0.045, 0.030));
  EXPECT_NO_THROW(InnerRateLoop{p});
}

TEST(InnerRateLoop, TorqueMatchesFormulaForKnownInputs) {
  const InnerRateLoop loop{InnerRateLoopParams{}};
  const Vector3d w(1.0, -2.0, 0.5), w_d(0.5, 1.0, -1.0);
  // I w_d = (0.0225, 0.045, -0.03); w x I w_d = (0.0375, 0.04125, 0.09);
  // I K (w - w_d) = 20 (0.045*0.5, 0.045*(-3), 0.03*1.5) = (0.45, -2.7, 0.9).
  ExpectVectorNear(loop.Compute(w, w_d), Vector3d(-0.4125, 2.74125, -0.81), 1e-14);
}

TEST(InnerRateLoop, TorqueUsesPerAxisGains) {
  InnerRateLoopParams p;
  p.k_omega = Vector3d(10.0, 20.0, 30.0);
  p.inertia_diagonal = Vector3d(1.0, 2.0, 3.0);
  const InnerRateLoop loop(p);
  // w = 0: no gyroscopic term, Gamma = I K w_d.
  ExpectVectorNear(loop.Compute(Vector3d::Zero(), Vector3d(1.0, 1.0, 1.0)),
                   Vector3d(10.0, 40.0, 90.0), 1e-14);
}

TEST(InnerRateLoop, AtDesiredRateTorqueCancelsGyroscopicTerm) {
  const InnerRateLoopParams p;
  const InnerRateLoop loop(p);
  const Vector3d w(0.7, -1.3, 2.1);
  const Vector3d gyro = w.cross(p.inertia_diagonal.cwiseProduct(w));
  ASSERT_GT(gyro.norm(), 1e-3);
  ExpectVectorNear(loop.Compute(w, w), gyro, 1e-15);
}

TEST(InnerRateLoop, ZeroErrorAndZeroRateGivesZeroTorque) {
  const InnerRateLoop loop{InnerRateLoopParams{}};
  EXPECT_EQ(loop.Compute(Vector3d::Zero(), Vector3d::Zero()), Vector3d::Zero());
}

TEST(InnerRateLoop, SingleAxisErrorDecaysAsExpMinus20t) {
  const InnerRateLoopParams p;
  const InnerRateLoop loop(p);
  for (int axis = 0; axis < 3; ++axis) {
    const Vector3d w_d = 1.5 * Vector3d::Unit(axis);
    const Vector3d w0 = -0.5 * Vector3d::Unit(axis);
    Vector3d w = w0;
    double t = 0.0;
    for (double t_check : {0.05, 0.1, 0.25, 0.5}) {
      const int steps = static_cast<int>(std::lround((t_check - t) / 1e-4));
      w = CloseLoop(loop, p.inertia_diagonal, w, w_d, 1e-4, steps);
      t = t_check;
      const Vector3d expected = w_d + (w0 - w_d) * std::exp(-20.0 * t);
      ExpectVectorNear(w, expected, 1e-10 * (w0 - w_d).norm());
    }
  }
}

TEST(InnerRateLoop, PerAxisGainsGiveTheirOwnDecayRates) {
  InnerRateLoopParams p;
  p.k_omega = Vector3d(5.0, 12.0, 30.0);
  const InnerRateLoop loop(p);
  for (int axis = 0; axis < 3; ++axis) {
    const Vector3d w_d = 0.8 * Vector3d::Unit(axis);
    const Vector3d w = CloseLoop(loop, p.inertia_diagonal, Vector3d::Zero(), w_d, 1e-4, 1000);
    const double expected = 0.8 * (1.0 - std::exp(-p.k_omega[axis] * 0.1));
    EXPECT_NEAR(w[axis], expected, 1e-10) << "axis " << axis;
  }
}

TEST(InnerRateLoop, GeneralErrorNormWeightedByInertiaDecaysAsExpMinus20t) {
  // With e = w - w_d: I e_dot = -w x (I e) - 20 I e, hence d/dt |I e| = -20 |I e| exactly
  // (w x I e is orthogonal to I e), for any constant w_d and any diagonal inertia.
  InnerRateLoopParams p;
  p.inertia_diagonal = Vector3d(0.045, 0.06, 0.03);
  const InnerRateLoop loop(p);
  const Vector3d& I = p.inertia_diagonal;
  const Vector3d w_d(1.0, -2.0, 0.7), w0(-3.0, 1.0, 2.5);
  const double n0 = I.cwiseProduct(w0 - w_d).norm();
  Vector3d w = w0;
  double t = 0.0;
  for (double t_check : {0.05, 0.1, 0.2, 0.4}) {
    const int steps = static_cast<int>(std::lround((t_check - t) / 1e-4));
    w = CloseLoop(loop, I, w, w_d, 1e-4, steps);
    t = t_check;
    EXPECT_NEAR(I.cwiseProduct(w - w_d).norm(), n0 * std::exp(-20.0 * t), 1e-9 * n0)
        << "t = " << t;
  }
}

TEST(InnerRateLoop, ConvergesToDesiredRateFromLargeError) {
  const InnerRateLoopParams p;
  const InnerRateLoop loop(p);
  const Vector3d w_d(0.5, -0.3, 0.0), w0(4.0, 3.0, -2.0);
  const Vector3d w = CloseLoop(loop, p.inertia_diagonal, w0, w_d, 1e-4, 10000);  // 1 s
  // |I e| e^{20 t} is invariant; the slowest bound gives |e| <= (I_max / I_min) |e0| e^-20.
  EXPECT_LE((w - w_d).norm(), 1.5 * (w0 - w_d).norm() * std::exp(-20.0) * 1.0001);
}

TEST(InnerRateLoop, NonPositiveGainIsRejectedWithFieldPath) {
  InnerRateLoopParams p;
  p.k_omega[1] = 0.0;
  const std::string msg = ValidationMessage(p);
  EXPECT_NE(msg.find("inner_loop.k_omega[1] = 0"), std::string::npos) << msg;
  p = InnerRateLoopParams{};
  p.k_omega[2] = -4.0;
  EXPECT_NE(ValidationMessage(p).find("inner_loop.k_omega[2] = -4"), std::string::npos);
}

TEST(InnerRateLoop, NaNInertiaIsRejectedWithFieldPath) {
  InnerRateLoopParams p;
  p.inertia_diagonal[0] = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = ValidationMessage(p);
  EXPECT_NE(msg.find("inner_loop.inertia_diagonal[0] = nan"), std::string::npos) << msg;
}

TEST(InnerRateLoop, ValidateUsesGivenPath) {
  InnerRateLoopParams p;
  p.inertia_diagonal[2] = -0.5;
  try {
    p.Validate("stack.inner");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stack.inner.inertia_diagonal[2] = -0.5"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hoverguard
