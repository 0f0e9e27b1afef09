#pragma once
// Equilibria of the constant-stick phases of Section V against their analytic values:
//   kStatic (Theorem 1):                 d_e = chi^{-1}(eta)
//   kFirstOrder, kTelemetryOpticalFlow:  d_e = chi^{-1}(kappa eta)          (Lemma 1)
//   kSecondOrder:                        d_e = chi^{-1}(omega0^2 eta)       (its equilibrium)
//   kOpticalFlow (Lemma 2):              d_e = d(0) chi^{-1}(kappa eta), d(0) at first detection

#include <string>
#include <vector>

#include "control/section_v_pilot.h"
#include "src/paper/wall_simulation.h"

namespace hoverguard {

struct PhaseReport {
  double t_begin = 0, t_end = 0;
  double eta = 0;               // eq. (9) during the phase
  double d_end = 0;             // d at the phase's end
  double d_analytic = 0;        // analytic equilibrium (eta > 0), NaN otherwise
  std::string analytic_formula;
  double relative_error = 0;    // (d_end - d_analytic) / d_analytic, NaN when eta <= 0
  double d_min_last_quarter = 0, d_max_last_quarter = 0;  // residual oscillation
  double sigma_end = 0;
  double velocity_error_end = 0;  // |x_dot - x_dot_xi| at the phase's end [m/s]
};

// The analytic equilibrium distance for stick intensity eta > 0, and its formula.
double AnalyticEquilibrium(const WallScenario& scenario, double eta, double first_detection_d);
std::string AnalyticFormula(SigmaMode mode);

std::vector<PhaseReport> AnalyzePhases(const WallScenario& scenario,
                                       const WallSimulationResult& result,
                                       const std::vector<StickPhase>& phases);

}  // namespace hoverguard
