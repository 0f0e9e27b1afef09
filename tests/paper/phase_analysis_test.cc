#include "src/paper/phase_analysis.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

// A synthetic trace: d(t) = 4 + t/100, sigma = t, stick 5 m/s then -1 m/s.
WallSimulationResult SyntheticTrace() {
  WallSimulationResult result;
  for (int k = 0; k <= 300; ++k) {
    TraceSample s;
    s.t = 0.1 * k;
    s.d = 4.0 + s.t / 100.0;
    s.sigma = s.t;
    s.stick_I = Eigen::Vector3d(s.t <= 20.0 ? 5.0 : -1.0, 0, 0);
    s.xdot_I = Eigen::Vector3d(0.5, 0, 0);
    result.trace.push_back(s);
  }
  result.first_detection_d = 10.0;
  return result;
}

TEST(PhaseAnalysis, ReportsDistanceAtPhaseEndBesideLemma1) {
  WallScenario scenario;
  scenario.sigma.mode = SigmaMode::kFirstOrder;
  scenario.chi = {16.0, 10.0};
  const std::vector<PhaseReport> phases =
      AnalyzePhases(scenario, SyntheticTrace(), {{0, 20, 5.0}, {20, 30, -1.0}});
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_DOUBLE_EQ(phases[0].eta, 5.0);
  EXPECT_NEAR(phases[0].d_end, 4.2, 1e-9);
  EXPECT_DOUBLE_EQ(phases[0].d_analytic, 7.5);
  EXPECT_NEAR(phases[0].relative_error, (4.2 - 7.5) / 7.5, 1e-9);
  EXPECT_NEAR(phases[0].d_min_last_quarter, 4.15, 1e-9);  // last quarter: t in [15, 20]
  EXPECT_NEAR(phases[0].d_max_last_quarter, 4.2, 1e-9);
  EXPECT_NEAR(phases[0].sigma_end, 20.0, 1e-9);
  EXPECT_NEAR(phases[0].velocity_error_end, 4.5, 1e-12);
  EXPECT_DOUBLE_EQ(phases[1].eta, -1.0);
  EXPECT_TRUE(std::isnan(phases[1].d_analytic));  // no equilibrium pulling away
  EXPECT_NEAR(phases[1].velocity_error_end, 1.5, 1e-12);
}

TEST(PhaseAnalysis, AnalyticEquilibriumFollowsTheSigmaMode) {
  WallScenario scenario;
  scenario.chi = {16.0, 10.0};
  scenario.sigma.mode = SigmaMode::kStatic;
  EXPECT_DOUBLE_EQ(AnalyticEquilibrium(scenario, 40.0, 0.0), 7.5);  // chi^-1(eta)
  scenario.sigma.mode = SigmaMode::kFirstOrder;
  EXPECT_DOUBLE_EQ(AnalyticEquilibrium(scenario, 5.0, 0.0), 7.5);  // chi^-1(kappa eta)
  scenario.sigma.mode = SigmaMode::kSecondOrder;
  scenario.sigma.omega0 = 2.0;
  EXPECT_DOUBLE_EQ(AnalyticEquilibrium(scenario, 10.0, 0.0), 7.5);  // chi^-1(omega0^2 eta)
  scenario.sigma.mode = SigmaMode::kOpticalFlow;
  scenario.chi = {80.0, 1.0};
  EXPECT_DOUBLE_EQ(AnalyticEquilibrium(scenario, 5.0, 8.0), 4.0);  // d0 chi^-1(kappa eta)
}

TEST(PhaseAnalysis, PhasesBeyondTheTraceAreSkipped) {
  WallScenario scenario;
  const std::vector<PhaseReport> phases =
      AnalyzePhases(scenario, SyntheticTrace(), {{0, 20, 5.0}, {40, 60, 15.0}});
  EXPECT_EQ(phases.size(), 1u);
}

}  // namespace
}  // namespace hoverguard
