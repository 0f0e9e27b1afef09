#include "src/paper/phase_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hoverguard {

double AnalyticEquilibrium(const WallScenario& scenario, double eta, double first_detection_d) {
  const PiecewiseChi chi(scenario.chi);
  const SigmaFilterParams& s = scenario.sigma;
  switch (s.mode) {
    case SigmaMode::kStatic: return chi.Inverse(eta);
    case SigmaMode::kFirstOrder:
    case SigmaMode::kTelemetryOpticalFlow: return chi.Inverse(s.kappa * eta);
    case SigmaMode::kSecondOrder: return chi.Inverse(s.omega0 * s.omega0 * eta);
    case SigmaMode::kOpticalFlow: return first_detection_d * chi.Inverse(s.kappa * eta);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string AnalyticFormula(SigmaMode mode) {
  switch (mode) {
    case SigmaMode::kStatic: return "chi^-1(eta)";
    case SigmaMode::kFirstOrder:
    case SigmaMode::kTelemetryOpticalFlow: return "chi^-1(kappa eta)";
    case SigmaMode::kSecondOrder: return "chi^-1(omega0^2 eta)";
    case SigmaMode::kOpticalFlow: return "d0 chi^-1(kappa eta)";
  }
  return "";
}

std::vector<PhaseReport> AnalyzePhases(const WallScenario& scenario,
                                       const WallSimulationResult& result,
                                       const std::vector<StickPhase>& phases) {
  std::vector<PhaseReport> reports;
  const auto& trace = result.trace;
  if (trace.empty()) return reports;
  for (const StickPhase& phase : phases) {
    // The last sample at or before the phase's end, and the samples of its last quarter.
    const double quarter_start = phase.t_end - 0.25 * (phase.t_end - phase.t_begin);
    const TraceSample* end = nullptr;
    PhaseReport r;
    r.t_begin = phase.t_begin;
    r.t_end = phase.t_end;
    r.d_min_last_quarter = std::numeric_limits<double>::infinity();
    r.d_max_last_quarter = -std::numeric_limits<double>::infinity();
    for (const TraceSample& s : trace) {
      if (s.t > phase.t_end + 1e-9) break;
      if (s.t >= quarter_start - 1e-9) {
        r.d_min_last_quarter = std::min(r.d_min_last_quarter, s.d);
        r.d_max_last_quarter = std::max(r.d_max_last_quarter, s.d);
      }
      end = &s;
    }
    if (end == nullptr || end->t < phase.t_begin) continue;
    r.eta = -phase.stick * Eigen::Vector3d::UnitX().dot(scenario.wall.n_I);  // (9), stick along e1
    r.d_end = end->d;
    r.sigma_end = end->sigma;
    r.velocity_error_end = (end->xdot_I - end->stick_I).norm();
    r.analytic_formula = AnalyticFormula(scenario.sigma.mode);
    if (r.eta > 0.0) {
      r.d_analytic = AnalyticEquilibrium(scenario, r.eta, result.first_detection_d);
      r.relative_error = (r.d_end - r.d_analytic) / r.d_analytic;
    } else {
      r.d_analytic = r.relative_error = std::numeric_limits<double>::quiet_NaN();
    }
    reports.push_back(r);
  }
  return reports;
}

}  // namespace hoverguard
