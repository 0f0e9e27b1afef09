// The paper's simulations (Section V) against the analytic equilibria of Lemmas 1 and 2 and
// properties 1-3 of Theorem 1.
#include "src/paper/paper_simulations.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "control/section_v_pilot.h"
#include "src/paper/paper_report.h"

namespace hoverguard {
namespace {

PaperSimulationReport RunSim(const std::string& id) {
  return RunPaperSimulation(MakePaperSimulation(id), PaperFlightStack());
}

// The stick of Section V after t = 80 s is -1 m/s: away from the wall.
void ExpectPullAwayConverges(const PaperRunReport& run) {
  const TraceSample& last = run.result.trace.back();
  ASSERT_NEAR(last.t, 100.0, 1e-9);
  EXPECT_LT(std::abs(last.sigma), 1e-6);                      // sigma decays to zero
  EXPECT_LT((last.xdot_I - last.stick_I).norm(), 1e-3);       // x_dot -> x_dot_xi
}

TEST(Simulation1, EquilibriaMatchLemma1WithinOnePercent) {
  const PaperSimulationReport report = RunSim("sim1");
  ASSERT_EQ(report.runs.size(), 1u);
  const PaperRunReport& run = report.runs.front();
  ASSERT_TRUE(run.result.finite);
  const double expected[] = {7.5, 5.0, 10.0 / 3.0, 2.5};  // chi^-1(8 eta), eta = 5, 10, 15, 20
  int checked = 0;
  for (const PhaseReport& phase : run.phases) {
    if (phase.eta <= 0) continue;
    EXPECT_NEAR(phase.d_analytic, expected[checked], 1e-12);
    EXPECT_LT(std::abs(phase.relative_error), 0.01)
        << "eta = " << phase.eta << ": d = " << phase.d_end << " vs " << phase.d_analytic;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
  EXPECT_GT(run.result.min_d, 0.0);  // property 1
  EXPECT_GT(run.result.min_d, 2.0);
  ExpectPullAwayConverges(run);      // property 3
}

TEST(Simulation2, BothCasesAvoidTheWallAndReportEquilibria) {
  for (const char* id : {"sim2a", "sim2b"}) {
    const PaperSimulationReport report = RunSim(id);
    const PaperRunReport& run = report.runs.front();
    ASSERT_TRUE(run.result.finite) << id;
    EXPECT_GT(run.result.min_d, 0.5) << id;  // no collision, with margin
    int reported = 0;
    for (const PhaseReport& phase : run.phases) {
      if (phase.eta <= 0) continue;
      EXPECT_TRUE(std::isfinite(phase.d_end));
      EXPECT_TRUE(std::isfinite(phase.d_analytic));  // d_e reported beside d
      ++reported;
    }
    EXPECT_EQ(reported, 4) << id;
    ExpectPullAwayConverges(run);
  }
  // Case 2 uses kappa* = 2 so that chi^-1(eta) equals sim1's chi^-1(kappa eta).
  const PaperSimulationReport sim2b = RunSim("sim2b");
  EXPECT_NEAR(sim2b.runs.front().phases.front().d_analytic, 7.5, 1e-12);
}

TEST(Simulation2, CaseOneWithoutSigmaDdotStillSettlesAtModerateSpeed) {
  // At eta = 5 m/s the missing sigma_ddot costs little: within 2% of d_e.
  const PaperRunReport run = RunSim("sim2a").runs.front();
  EXPECT_LT(std::abs(run.phases.front().relative_error), 0.02);
}

TEST(Simulation3, EquilibriaMatchLemma2ForEachInitialDistance) {
  const PaperSimulationReport report = RunSim("sim3");
  ASSERT_EQ(report.runs.size(), Simulation3InitialDistances().size() + 1);
  for (const PaperRunReport& run : report.runs) {
    ASSERT_TRUE(run.result.finite) << run.scenario.label;
    EXPECT_GT(run.result.min_d, 0.0) << run.scenario.label;
    const double d0 = run.result.first_detection_d;  // Lemma 2's d(0): distance at detection
    EXPECT_NEAR(d0, std::min(run.scenario.wall.Distance(run.scenario.p0_I), 10.0), 0.01);
    for (const PhaseReport& phase : run.phases) {
      if (phase.eta <= 0) continue;
      // d_e = d0 chi^-1(kappa eta), chi of (18) with d* = 1.
      EXPECT_NEAR(phase.d_analytic,
                  d0 * PiecewiseChi(run.scenario.chi).Inverse(8.0 * phase.eta), 1e-12);
      // The paper expects poor damping for small d0 at large eta (Fig. 5): for d0 = 3 m the
      // 20 s and 10 s phases at eta >= 15 end before the oscillation has died out.
      if (d0 < 4.0 && phase.eta >= 15) continue;
      EXPECT_LT(std::abs(phase.relative_error), 0.01)
          << run.scenario.label << " eta = " << phase.eta << ": d = " << phase.d_end
          << " vs " << phase.d_analytic;
    }
    ExpectPullAwayConverges(run);
  }
}

TEST(Simulation3, SmallInitialDistanceOscillatesAboutTheLemma2Equilibrium) {
  // d0 = 3 m with eta = 15 held for 120 s: d_e = 3 * 1/6 = 0.5 m. The paper warns of poor
  // damping here (Fig. 5); measured, the oscillation of about +-0.06 m does not die out, but it
  // stays centred on d_e and clear of the wall.
  WallScenario scenario = MakePaperSimulation("sim3").runs.front();
  scenario.p0_I = Eigen::Vector3d(-3.0, 0.0, 0.0);
  scenario.duration = 120.0;
  const WallSimulationResult result = RunWallSimulation(
      scenario, PaperFlightStack(), [](double) { return Eigen::Vector3d(15.0, 0.0, 0.0); });
  ASSERT_TRUE(result.finite);
  double lo = 1e9, hi = -1e9, sum = 0.0;
  int n = 0;
  for (const TraceSample& s : result.trace) {
    if (s.t < 100.0) continue;
    lo = std::min(lo, s.d);
    hi = std::max(hi, s.d);
    sum += s.d;
    ++n;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.01);
  EXPECT_GT(lo, 0.85 * 0.5);
  EXPECT_LT(hi, 1.15 * 0.5);
  EXPECT_GT(result.min_d, 0.2);
}

// The paper claims sim3's d(t) equals Fig. 2's when d0 > 10 m. With the printed kappa* = 80
// the equilibria are half of sim1's; kappa* = 160 = kappa*_1 d*_1 makes the claim hold.
TEST(Simulation3, PaperClaimHoldsOnlyWithKappaStar160) {
  const PaperRunReport sim1 = RunSim("sim1").runs.front();
  const PaperSimulationReport sim3 = RunSim("sim3");
  const PaperRunReport& printed = sim3.runs.front();
  const PaperRunReport& corrected = sim3.runs.back();
  ASSERT_EQ(printed.scenario.chi.kappa_star, 80.0);
  ASSERT_EQ(corrected.scenario.chi.kappa_star, 160.0);
  const Simulation3Claim as_printed = CompareWithSimulation1(printed, sim1);
  const Simulation3Claim fixed = CompareWithSimulation1(corrected, sim1);
  EXPECT_GT(as_printed.max_abs_d_difference, 2.0);
  // d_e = 10 chi_80,1^-1(8 eta) (detection at 10 m) instead of 7.5, 5, 3.33, 2.5 m.
  const double printed_equilibria[] = {5.0, 2.5, 5.0 / 3.0, 1.25};
  ASSERT_EQ(as_printed.d_end_sim3.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(as_printed.d_end_sim3[i], printed_equilibria[i], 0.01 * printed_equilibria[i]);
  }
  EXPECT_LT(fixed.max_abs_d_difference, 0.05);
}

// Section III's second-order filter needs neither d_dot nor d_ddot; the paper reports good
// performance without a proof. With w0^2 = kappa its equilibria are Lemma 1's; with the default
// xi = 2 (sigma_filter.h) it avoids the wall on the whole profile, oscillating at eta = 20.
TEST(SecondOrderFilter, AvoidsTheWallOnSectionVProfileWithoutDDot) {
  WallScenario scenario = MakePaperSimulation("sim1").runs.front();
  scenario.sigma.mode = SigmaMode::kSecondOrder;
  scenario.measure_d_dot = false;
  scenario.measure_d_ddot = false;
  const WallSimulationResult result = RunWallSimulation(scenario, PaperFlightStack(), SectionVStick);
  ASSERT_TRUE(result.finite);
  EXPECT_GT(result.min_d, 0.5);
  const std::vector<PhaseReport> phases =
      AnalyzePhases(scenario, result, SectionVConstantPhases(scenario.duration));
  ASSERT_EQ(phases.size(), 5u);
  EXPECT_DOUBLE_EQ(phases[0].d_analytic, 7.5);
  EXPECT_LT(std::abs(phases[0].relative_error), 0.01);  // eta = 5
  EXPECT_LT(std::abs(phases[2].relative_error), 0.01);  // eta = 15
  EXPECT_LT(phases.back().sigma_end, 1e-3);             // pulling away: sigma decays
}

// Telemetry with optical flow: d_dot = -phi_perp d is exact here, so the run is Simulation 1's.
TEST(TelemetryWithOpticalFlow, ReproducesSimulation1) {
  const PaperRunReport sim1 = RunSim("sim1").runs.front();
  WallScenario scenario = sim1.scenario;
  scenario.sigma.mode = SigmaMode::kTelemetryOpticalFlow;
  scenario.measure_d_dot = false;
  const WallSimulationResult result = RunWallSimulation(scenario, PaperFlightStack(), SectionVStick);
  ASSERT_EQ(result.trace.size(), sim1.result.trace.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < result.trace.size(); ++i) {
    worst = std::max(worst, std::abs(result.trace[i].d - sim1.result.trace[i].d));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(PaperSimulations, UnknownIdIsRefusedNamingIt) {
  try {
    MakePaperSimulation("sim9");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"sim9\""), std::string::npos);
  }
}

}  // namespace
}  // namespace hoverguard
