// Tests of control/external_force_observer.h: third-order high-gain observer of F_e, F_e_dot.

#include "control/external_force_observer.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace hoverguard {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kMass = 2.5;

Quaterniond Tilt() {
  return Quaterniond(AngleAxisd(0.35, Vector3d(1.0, -2.0, 0.5).normalized()));
}

// True translational motion m x_ddot = -T R e3 + F0 + F1 t at constant attitude and thrust:
// x_dot(t) = x_dot0 + ((-T R e3 + F0) t + F1 t^2 / 2) / m, exactly.
struct Truth {
  Vector3d xdot0 = Vector3d(1.0, -2.0, 0.5);
  Quaterniond q = Tilt();
  double thrust = 20.0;
  Vector3d F0 = Vector3d(3.0, -1.5, 2.5 * 9.81);
  Vector3d F1 = Vector3d::Zero();
  Vector3d Xdot(double t) const {
    const Vector3d thrust_I = -thrust * (q * Vector3d::UnitZ());
    return xdot0 + ((thrust_I + F0) * t + 0.5 * F1 * t * t) / kMass;
  }
  Vector3d F(double t) const { return F0 + F1 * t; }
};

ExternalForceObserverParams Params(double bandwidth = 20.0) {
  ExternalForceObserverParams p;
  p.bandwidth = bandwidth;
  p.mass = kMass;
  return p;
}

// Runs the observer from `s` for `steps` steps of dt; measurement x_dot(t_k) at each step.
ExternalForceObserverState RunObserver(const ExternalForceObserver& obs, const Truth& truth,
                               ExternalForceObserverState s, double dt, int steps) {
  for (int k = 0; k < steps; ++k) s = obs.Step(s, truth.Xdot(k * dt), truth.q, truth.thrust, dt);
  return s;
}

std::string ValidationMessage(const ExternalForceObserverParams& p) {
  try {
    ExternalForceObserver obs(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ExternalForceObserver, ExactEstimateIsAnEquilibrium) {
  const ExternalForceObserver obs(Params());
  const Truth truth;
  ExternalForceObserverState s;
  s.xdot_hat = truth.Xdot(0.0);
  s.F_hat = truth.F0;
  const ExternalForceObserverState end = RunObserver(obs, truth, s, 1e-3, 1000);
  EXPECT_LE((end.F_hat - truth.F0).norm(), 1e-11);
  EXPECT_LE(end.F_dot_hat.norm(), 1e-10);
  EXPECT_LE((end.xdot_hat - truth.Xdot(1.0)).norm(), 1e-11);
}

TEST(ExternalForceObserver, ConstantForceIsRecoveredFromZeroInitialEstimate) {
  const ExternalForceObserver obs(Params());
  const Truth truth;
  ExternalForceObserverState s;
  s.xdot_hat = truth.Xdot(0.0);
  const ExternalForceObserverState end = RunObserver(obs, truth, s, 1e-3, 2000);  // 2 s
  EXPECT_LE((end.F_hat - truth.F0).norm(), 1e-8 * truth.F0.norm())
      << end.F_hat.transpose() << " vs " << truth.F0.transpose();
  EXPECT_LE(end.F_dot_hat.norm(), 1e-6 * truth.F0.norm());
  EXPECT_LE((end.xdot_hat - truth.Xdot(2.0)).norm(), 1e-9);
}

TEST(ExternalForceObserver, ConstantForceErrorAfterOneSecondIsBelow1e5OfInitial) {
  const ExternalForceObserver obs(Params(20.0));
  const Truth truth;
  ExternalForceObserverState s;
  s.xdot_hat = truth.Xdot(0.0);
  const ExternalForceObserverState end = RunObserver(obs, truth, s, 1e-3, 1000);
  EXPECT_LT((end.F_hat - truth.F0).norm(), 1e-5 * truth.F0.norm());
}

TEST(ExternalForceObserver, ErrorDecaysWithTriplePoleAtMinusBandwidth) {
  // Error from F_hat(0) = 0, x_dot_hat(0) = x_dot(0): with poles (s + w)^3 and l = (3w, 3w^2, w^3),
  //   F - F_hat     = F e^{-wt} (1 + wt - (wt)^2),
  //   F_dot_hat     = F w^3 t^2 e^{-wt} / 2        (i.e. -(error in F_dot)).
  const double w = 20.0, dt = 1e-5;
  const ExternalForceObserver obs(Params(w));
  const Truth truth;
  const Vector3d& E = truth.F0;
  ExternalForceObserverState s;
  s.xdot_hat = truth.Xdot(0.0);
  int k = 0;
  for (double t : {0.02, 0.05, 0.1, 0.2, 0.3}) {
    const int target = static_cast<int>(std::lround(t / dt));
    for (; k < target; ++k) s = obs.Step(s, truth.Xdot(k * dt), truth.q, truth.thrust, dt);
    const double x = w * t;
    const Vector3d F_err_expected = E * std::exp(-x) * (1.0 + x - x * x);
    const Vector3d F_dot_expected = E * w * x * x * std::exp(-x) / 2.0;
    EXPECT_LE((truth.F0 - s.F_hat - F_err_expected).norm(), 2e-3 * E.norm()) << "t = " << t;
    EXPECT_LE((s.F_dot_hat - F_dot_expected).norm(), 2e-3 * w * E.norm()) << "t = " << t;
  }
}

TEST(ExternalForceObserver, HigherBandwidthConvergesFaster) {
  const Truth truth;
  auto error_at = [&](double w) {
    const ExternalForceObserver obs(Params(w));
    ExternalForceObserverState s;
    s.xdot_hat = truth.Xdot(0.0);
    return (RunObserver(obs, truth, s, 1e-4, 5000).F_hat - truth.F0).norm();  // 0.5 s
  };
  // Closed form at t = 0.5: |1 + x - x^2| e^-x for x = 5 and 10: 0.128 vs 0.0041.
  const double e5 = error_at(10.0), e10 = error_at(20.0);
  EXPECT_NEAR(e5 / truth.F0.norm(), 19.0 * std::exp(-5.0), 2e-3);
  EXPECT_NEAR(e10 / truth.F0.norm(), 89.0 * std::exp(-10.0), 2e-4);
}

TEST(ExternalForceObserver, RampForceIsTrackedWithoutSteadyErrorOnForceRate) {
  const double dt = 1e-3;
  const ExternalForceObserver obs(Params());
  Truth truth;
  truth.F1 = Vector3d(2.0, -4.0, 1.0);
  ExternalForceObserverState s;
  s.xdot_hat = truth.Xdot(0.0);
  const int steps = 3000;  // 3 s
  const ExternalForceObserverState end = RunObserver(obs, truth, s, dt, steps);
  const double t = steps * dt;
  EXPECT_LE((end.F_dot_hat - truth.F1).norm(), 1e-8) << end.F_dot_hat.transpose();
  // Forward Euler with the measurement at t_k: the steady estimate is the step's mean force,
  // F(t_k + dt/2); the continuous-time steady error is zero and the lag is O(dt).
  EXPECT_LE((end.F_hat - truth.F(t + 0.5 * dt)).norm(), 1e-8) << end.F_hat.transpose();
  EXPECT_LE((end.F_hat - truth.F(t)).norm(), 0.5 * dt * truth.F1.norm() + 1e-8);
  EXPECT_LE((end.xdot_hat - truth.Xdot(t)).norm(), 1e-9);
}

TEST(ExternalForceObserver, RampSteadyLagShrinksWithStep) {
  Truth truth;
  truth.F1 = Vector3d(0.0, 0.0, 5.0);
  const ExternalForceObserver obs(Params());
  for (double dt : {1e-3, 5e-4}) {
    ExternalForceObserverState s;
    s.xdot_hat = truth.Xdot(0.0);
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    const ExternalForceObserverState end = RunObserver(obs, truth, s, dt, steps);
    EXPECT_NEAR((end.F_hat - truth.F(2.0)).z(), 0.5 * dt * 5.0, 1e-8) << "dt " << dt;
  }
}

TEST(ExternalForceObserver, UsesThrustAlongMinusBodyE3) {
  // Same truth seen at two different attitudes/thrusts must give the same F_hat: if the thrust
  // direction were wrong, F_hat would absorb the thrust error.
  Truth a;
  Truth b;
  b.q = Quaterniond(AngleAxisd(-0.8, Vector3d::UnitY()));
  b.thrust = 35.0;
  const ExternalForceObserver obs(Params());
  for (const Truth* truth : {&a, &b}) {
    ExternalForceObserverState s;
    s.xdot_hat = truth->Xdot(0.0);
    const ExternalForceObserverState end = RunObserver(obs, *truth, s, 1e-3, 2000);
    EXPECT_LE((end.F_hat - truth->F0).norm(), 1e-7);
  }
}

TEST(ExternalForceObserver, TracksConstantForceWhileAttitudeRotates) {
  // R = Rx(omega t), constant thrust; x_dot known in closed form. The observer holds R and T over
  // each step, so the residual is O(T omega dt).
  const double omega = 1.0, thrust = 25.0, dt = 1e-3;
  const Vector3d F(1.0, 2.0, 2.5 * 9.81);
  auto xdot = [&](double t) {
    const Vector3d int_b3(0.0, (std::cos(omega * t) - 1.0) / omega, std::sin(omega * t) / omega);
    return Vector3d((F * t - thrust * int_b3) / kMass);
  };
  const ExternalForceObserver obs(Params());
  ExternalForceObserverState s;
  for (int k = 0; k < 3000; ++k) {
    const Quaterniond q(AngleAxisd(omega * k * dt, Vector3d::UnitX()));
    s = obs.Step(s, xdot(k * dt), q, thrust, dt);
  }
  EXPECT_LE((s.F_hat - F).norm(), thrust * omega * dt);
  EXPECT_LE(s.F_dot_hat.norm(), 0.5);  // the thrust force's rotation rate is 25 N/s
}

TEST(ExternalForceObserver, SingleStepMatchesTheStatedUpdate) {
  const double w = 20.0, dt = 0.01;
  const ExternalForceObserver obs(Params(w));
  ExternalForceObserverState s;
  s.xdot_hat = Vector3d(1.0, 0.0, 0.0);
  s.F_hat = Vector3d(0.0, 0.0, 20.0);
  s.F_dot_hat = Vector3d(0.5, 0.0, 0.0);
  const Vector3d xdot(1.5, 0.0, 0.0);  // error (0.5, 0, 0)
  const ExternalForceObserverState n = obs.Step(s, xdot, Quaterniond::Identity(), 10.0, dt);
  // x_dot_hat: 1 + 0.01 ((0,0,-10) + (0,0,20))/2.5 + 0.01*60*0.5 = (1.3, 0, 0.04)
  EXPECT_LE((n.xdot_hat - Vector3d(1.3, 0.0, 0.04)).norm(), 1e-14);
  // F_hat: (0,0,20) + 0.01 ((0.5,0,0) + 2.5*1200*0.5) = (15.005, 0, 20)
  EXPECT_LE((n.F_hat - Vector3d(15.005, 0.0, 20.0)).norm(), 1e-12);
  // F_dot_hat: 0.5 + 0.01*2.5*8000*0.5 = 100.5
  EXPECT_LE((n.F_dot_hat - Vector3d(100.5, 0.0, 0.0)).norm(), 1e-12);
}

TEST(ExternalForceObserver, NonPositiveBandwidthIsRejectedWithFieldPath) {
  ExternalForceObserverParams p = Params();
  p.bandwidth = 0.0;
  const std::string msg = ValidationMessage(p);
  EXPECT_NE(msg.find("observer.bandwidth = 0"), std::string::npos) << msg;
  p.bandwidth = -3.0;
  EXPECT_NE(ValidationMessage(p).find("observer.bandwidth = -3"), std::string::npos);
}

TEST(ExternalForceObserver, NaNMassIsRejectedWithFieldPath) {
  ExternalForceObserverParams p = Params();
  p.mass = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = ValidationMessage(p);
  EXPECT_NE(msg.find("observer.mass = nan"), std::string::npos) << msg;
}

}  // namespace
}  // namespace hoverguard
