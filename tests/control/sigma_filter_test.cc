#include "control/sigma_filter.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

std::shared_ptr<const ChiFunction> Chi(double kappa_star, double d_star) {
  return std::make_shared<PiecewiseChi>(PiecewiseChi::Params{kappa_star, d_star});
}

SigmaFilterParams Mode(SigmaMode mode) {
  SigmaFilterParams params;
  params.mode = mode;
  return params;
}

SigmaMeasurement Telemetry(double d, double d_dot, double d_ddot = 0.0) {
  SigmaMeasurement m;
  m.detected = true;
  m.d = d;
  m.has_d_dot = true;
  m.d_dot = d_dot;
  m.has_d_ddot = true;
  m.d_ddot = d_ddot;
  m.phi_perp = -d_dot / d;
  return m;
}

// chi(d / d0): the function of Lemma 2's proof, eq. (17).
class RescaledChi final : public ChiFunction {
 public:
  RescaledChi(std::shared_ptr<const ChiFunction> chi, double d0) : chi_(std::move(chi)), d0_(d0) {}
  double Value(double d) const override { return chi_->Value(d / d0_); }
  double Derivative(double d) const override { return chi_->Derivative(d / d0_) / d0_; }
  double SecondDerivative(double d) const override {
    return chi_->SecondDerivative(d / d0_) / (d0_ * d0_);
  }
  double ActivationDistance() const override { return d0_ * chi_->ActivationDistance(); }

 private:
  std::shared_ptr<const ChiFunction> chi_;
  double d0_;
};

TEST(SigmaFilter, FirstOrderFollowsEquation15) {
  const SigmaFilter filter(Mode(SigmaMode::kFirstOrder), Chi(16, 10));
  SigmaState state;
  state.sigma = 3.0;
  const SigmaMeasurement m = Telemetry(7.0, -2.0);
  const SigmaOutput out = filter.Evaluate(state, m);
  const double chi = 16.0 * 3.0;  // kappa* (d* - d)
  EXPECT_DOUBLE_EQ(out.sigma, 3.0);
  EXPECT_DOUBLE_EQ(out.sigma_dot, -8.0 * 3.0 + chi);
  EXPECT_DOUBLE_EQ(out.sigma_ddot, -8.0 * out.sigma_dot + (-16.0) * (-2.0));
  EXPECT_DOUBLE_EQ(filter.Step(state, m, 1e-3).sigma, 3.0 + 1e-3 * out.sigma_dot);
}

TEST(SigmaFilter, FirstOrderSettlesAtChiOverKappa) {
  const SigmaFilter filter(Mode(SigmaMode::kFirstOrder), Chi(16, 10));
  SigmaState state;
  for (int k = 0; k < 5000; ++k) state = filter.Step(state, Telemetry(7.5, 0.0), 1e-3);
  EXPECT_NEAR(state.sigma, 16.0 * 2.5 / 8.0, 1e-12);  // chi(d_e) = kappa eta, eta = 5
}

TEST(SigmaFilter, SigmaDotAndDdotAreTheDerivativesAlongATrajectory) {
  // Along d(t) = 9 - 1.5 t, sigma_dot and sigma_ddot must match finite differences of sigma.
  for (SigmaMode mode : {SigmaMode::kFirstOrder, SigmaMode::kStatic, SigmaMode::kSecondOrder,
                         SigmaMode::kTelemetryOpticalFlow}) {
    const SigmaFilter filter(Mode(mode), Chi(16, 10));
    const double dt = 1e-5;
    SigmaState state;
    std::vector<SigmaOutput> history;
    for (int k = 0; k <= 300000; ++k) {
      const double t = k * dt;
      const SigmaMeasurement m = Telemetry(9.0 - 1.5 * t, -1.5, 0.0);
      history.push_back(filter.Evaluate(state, m));
      state = filter.Step(state, m, dt);
    }
    const int k = 200000;  // t = 2 s, d = 6 m: inside the linear branch, away from kinks
    const double sigma_dot_fd = (history[k + 1].sigma - history[k - 1].sigma) / (2 * dt);
    const double sigma_ddot_fd = (history[k + 1].sigma_dot - history[k - 1].sigma_dot) / (2 * dt);
    EXPECT_NEAR(history[k].sigma_dot, sigma_dot_fd, 1e-3 * (1 + std::abs(sigma_dot_fd)))
        << SigmaModeName(mode);
    EXPECT_NEAR(history[k].sigma_ddot, sigma_ddot_fd, 2e-3 * (1 + std::abs(sigma_ddot_fd)))
        << SigmaModeName(mode);
  }
}

TEST(SigmaFilter, StaticModeUsesDDdotInSigmaDdot) {
  // Theorem 1: sigma = chi(d), sigma_ddot = chi'' d_dot^2 + chi' d_ddot (1/s branch).
  const SigmaFilter filter(Mode(SigmaMode::kStatic), Chi(16, 10));
  const double d = 2.0, d_dot = -1.0, d_ddot = 0.5;
  const SigmaOutput out = filter.Evaluate({}, Telemetry(d, d_dot, d_ddot));
  const double c = 16.0 * 100.0 / 4.0;  // chi = c / d
  EXPECT_DOUBLE_EQ(out.sigma, c / d);
  EXPECT_DOUBLE_EQ(out.sigma_dot, -c / (d * d) * d_dot);
  EXPECT_DOUBLE_EQ(out.sigma_ddot, 2 * c / (d * d * d) * d_dot * d_dot - c / (d * d) * d_ddot);
}

TEST(SigmaFilter, Simulation2SetsUnmeasuredDerivativesToZero) {
  SigmaMeasurement m = Telemetry(6.0, -3.0, 1.0);
  m.has_d_dot = false;
  m.has_d_ddot = false;
  // Case 1: eq. (15) without d_dot: sigma_ddot = 0, sigma_dot still exact.
  const SigmaFilter first(Mode(SigmaMode::kFirstOrder), Chi(16, 10));
  SigmaState state;
  state.sigma = 1.0;
  const SigmaOutput case1 = first.Evaluate(state, m);
  EXPECT_DOUBLE_EQ(case1.sigma_dot, -8.0 + 16.0 * 4.0);
  EXPECT_EQ(case1.sigma_ddot, 0.0);
  // Case 2: sigma = chi(d) with sigma_dot = sigma_ddot = 0.
  const SigmaFilter fixed(Mode(SigmaMode::kStatic), Chi(2, 10));
  const SigmaOutput case2 = fixed.Evaluate({}, m);
  EXPECT_DOUBLE_EQ(case2.sigma, 2.0 * 4.0);
  EXPECT_EQ(case2.sigma_dot, 0.0);
  EXPECT_EQ(case2.sigma_ddot, 0.0);
}

TEST(SigmaFilter, SigmaDecaysToZeroWhenObstacleIsLost) {
  const SigmaFilter filter(Mode(SigmaMode::kFirstOrder), Chi(16, 10));
  SigmaState state;
  state.sigma = 10.0;
  SigmaMeasurement lost;  // detected = false
  const double dt = 1e-4;
  for (int k = 0; k < 10000; ++k) state = filter.Step(state, lost, dt);  // 1 s
  EXPECT_NEAR(state.sigma, 10.0 * std::exp(-8.0), 1e-3 * 10.0 * std::exp(-8.0) + 1e-4);
  const SigmaOutput out = filter.Evaluate(state, lost);
  EXPECT_DOUBLE_EQ(out.sigma_dot, -8.0 * state.sigma);
  EXPECT_DOUBLE_EQ(out.sigma_ddot, 64.0 * state.sigma);
}

TEST(SigmaFilter, SecondOrderSettlesAtChiOverOmega0Squared) {
  SigmaFilterParams params = Mode(SigmaMode::kSecondOrder);
  params.xi = 0.8;
  params.omega0 = 3.0;
  const SigmaFilter filter(params, Chi(16, 10));
  SigmaState state;
  for (int k = 0; k < 20000; ++k) state = filter.Step(state, Telemetry(8.0, 0.0), 1e-3);
  EXPECT_NEAR(state.sigma, 16.0 * 2.0 / 9.0, 1e-9);
  EXPECT_NEAR(state.sigma_dot, 0.0, 1e-9);
}

TEST(SigmaFilter, OpticalFlowIntegratesRhoToLogDistanceRatio) {
  const SigmaFilter filter(Mode(SigmaMode::kOpticalFlow), Chi(80, 1));
  const double d0 = 8.0, speed = 2.0, dt = 1e-5;
  SigmaState state;
  double t = 0.0;
  for (int k = 0; k < 200000; ++k, t += dt) {  // 2 s: d from 8 to 4
    const double d = d0 - speed * t;
    state = filter.Step(state, Telemetry(d, -speed), dt);
  }
  EXPECT_TRUE(state.rho_started);
  EXPECT_NEAR(state.rho, std::log((d0 - speed * t) / d0), 1e-4);
}

// Lemma 2's proof: with rho = ln(d/d0), eq. (16) is eq. (15) with chi_bar(d) = chi(d / d0).
TEST(SigmaFilter, OpticalFlowEqualsFirstOrderWithRescaledChi) {
  const double d0 = 6.0, dt = 1e-5;
  const auto chi = Chi(80, 1);
  const SigmaFilter flow(Mode(SigmaMode::kOpticalFlow), chi);
  const SigmaFilter telemetry(Mode(SigmaMode::kFirstOrder), std::make_shared<RescaledChi>(chi, d0));
  SigmaState a, b;
  SigmaOutput out_a, out_b;
  for (int k = 0; k < 150000; ++k) {  // d(t) = 6 - 3 t + t^2, down to 3.75 m
    const double t = k * dt, d = d0 - 3 * t + t * t, d_dot = -3 + 2 * t;
    const SigmaMeasurement m = Telemetry(d, d_dot);
    out_a = flow.Evaluate(a, m);
    out_b = telemetry.Evaluate(b, m);
    a = flow.Step(a, m, dt);
    b = telemetry.Step(b, m, dt);
  }
  EXPECT_GT(out_b.sigma, 1.0);
  EXPECT_NEAR(out_a.sigma, out_b.sigma, 1e-3 * out_b.sigma);
  EXPECT_NEAR(out_a.sigma_dot, out_b.sigma_dot, 1e-3 * std::abs(out_b.sigma_dot) + 1e-3);
  EXPECT_NEAR(out_a.sigma_ddot, out_b.sigma_ddot, 1e-3 * std::abs(out_b.sigma_ddot) + 1e-3);
}

TEST(SigmaFilter, TelemetryWithOpticalFlowRecoversDDotFromFlow) {
  // d_dot = -phi_perp d: with phi_perp from the true d_dot, the result equals kFirstOrder's.
  const SigmaFilter combined(Mode(SigmaMode::kTelemetryOpticalFlow), Chi(16, 10));
  const SigmaFilter first(Mode(SigmaMode::kFirstOrder), Chi(16, 10));
  SigmaState state;
  state.sigma = 2.0;
  SigmaMeasurement m = Telemetry(3.0, -4.0);
  m.has_d_dot = false;  // only the flow carries the rate
  const SigmaOutput a = combined.Evaluate(state, m);
  const SigmaOutput b = first.Evaluate(state, Telemetry(3.0, -4.0));
  EXPECT_DOUBLE_EQ(a.sigma_dot, b.sigma_dot);
  EXPECT_NEAR(a.sigma_ddot, b.sigma_ddot, 1e-12 * std::abs(b.sigma_ddot));
}

TEST(SigmaFilter, MeasuredCollisionStaysFinite) {
  for (SigmaMode mode : {SigmaMode::kStatic, SigmaMode::kFirstOrder, SigmaMode::kSecondOrder}) {
    const SigmaFilter filter(Mode(mode), Chi(16, 10));
    const SigmaOutput out = filter.Evaluate({}, Telemetry(-0.5, -1.0, 0.0));
    EXPECT_TRUE(std::isfinite(out.sigma) && std::isfinite(out.sigma_dot) &&
                std::isfinite(out.sigma_ddot))
        << SigmaModeName(mode);
  }
}

TEST(SigmaFilter, ModeNamesRoundTripAndUnknownNamesAreRefused) {
  for (SigmaMode mode : {SigmaMode::kStatic, SigmaMode::kFirstOrder, SigmaMode::kSecondOrder,
                         SigmaMode::kOpticalFlow, SigmaMode::kTelemetryOpticalFlow}) {
    EXPECT_EQ(ParseSigmaMode("sigma.mode", SigmaModeName(mode)), mode);
  }
  try {
    ParseSigmaMode("mission.sigma.mode", "third_order");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mission.sigma.mode = \"third_order\""), std::string::npos);
  }
}

TEST(SigmaFilter, RefusesBadParametersNamingThem) {
  SigmaFilterParams params;
  params.kappa = -8.0;
  try {
    SigmaFilter filter(params, Chi(16, 10));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "sigma.kappa = -8: must be finite and > 0");
  }
  params = {};
  params.omega0 = std::nan("");
  EXPECT_THROW(SigmaFilter(params, Chi(16, 10)), std::invalid_argument);
  EXPECT_THROW(SigmaFilter(SigmaFilterParams{}, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
