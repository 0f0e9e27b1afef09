#include "control/sigma_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {

const char* SigmaModeName(SigmaMode mode) {
  switch (mode) {
    case SigmaMode::kStatic: return "static";
    case SigmaMode::kFirstOrder: return "first_order";
    case SigmaMode::kSecondOrder: return "second_order";
    case SigmaMode::kOpticalFlow: return "optical_flow";
    case SigmaMode::kTelemetryOpticalFlow: return "telemetry_optical_flow";
  }
  return "unknown";
}

SigmaMode ParseSigmaMode(const std::string& path, const std::string& text) {
  for (SigmaMode mode : {SigmaMode::kStatic, SigmaMode::kFirstOrder, SigmaMode::kSecondOrder,
                         SigmaMode::kOpticalFlow, SigmaMode::kTelemetryOpticalFlow}) {
    if (text == SigmaModeName(mode)) return mode;
  }
  throw std::invalid_argument(path + " = \"" + text +
                              "\": must be one of static, first_order, second_order, "
                              "optical_flow, telemetry_optical_flow");
}

void SigmaFilterParams::Validate(const std::string& path) const {
  RequirePositive(path + ".kappa", kappa);
  RequirePositive(path + ".xi", xi);
  RequirePositive(path + ".omega0", omega0);
  RequirePositive(path + ".d_floor", d_floor);
}

SigmaFilter::SigmaFilter(const SigmaFilterParams& params, std::shared_ptr<const ChiFunction> chi)
    : params_(params), chi_(std::move(chi)) {
  params_.Validate("sigma");
  if (!chi_) throw std::invalid_argument("sigma.chi: a chi function is required");
}

SigmaFilter::ChiTerms SigmaFilter::Terms(const SigmaState& state,
                                         const SigmaMeasurement& m) const {
  ChiTerms terms;
  if (!m.detected) {  // out of range: chi's argument is beyond d*, chi = chi' = 0
    terms.has_rate = true;
    return terms;
  }
  if (params_.mode == SigmaMode::kOpticalFlow) {
    // Eq. (16): chi(e^rho) with rho_dot = -phi_perp, so d/dt chi(e^rho) = -chi'(e^rho) e^rho phi_perp.
    const double ratio = std::max(std::exp(state.rho_started ? state.rho : 0.0), params_.d_floor);
    terms.chi = chi_->Value(ratio);
    terms.chi_rate = -chi_->Derivative(ratio) * ratio * m.phi_perp;
    terms.has_rate = true;
    return terms;
  }
  const double d = std::max(m.d, params_.d_floor);
  terms.chi = chi_->Value(d);
  if (params_.mode == SigmaMode::kTelemetryOpticalFlow) {
    terms.chi_rate = chi_->Derivative(d) * (-m.phi_perp * m.d);  // d_dot = -phi_perp d
    terms.has_rate = true;
  } else if (m.has_d_dot) {
    terms.chi_rate = chi_->Derivative(d) * m.d_dot;
    terms.has_rate = true;
  }
  return terms;
}

SigmaOutput SigmaFilter::Evaluate(const SigmaState& state, const SigmaMeasurement& m) const {
  const ChiTerms terms = Terms(state, m);
  const double kappa = params_.kappa;
  SigmaOutput out;
  switch (params_.mode) {
    case SigmaMode::kStatic: {  // Theorem 1: sigma = chi(d)
      out.sigma = terms.chi;
      if (m.detected && m.has_d_dot) {
        const double d = std::max(m.d, params_.d_floor);
        out.sigma_dot = terms.chi_rate;
        out.sigma_ddot = chi_->SecondDerivative(d) * m.d_dot * m.d_dot +
                         (m.has_d_ddot ? chi_->Derivative(d) * m.d_ddot : 0.0);
      }
      break;
    }
    case SigmaMode::kFirstOrder:
    case SigmaMode::kTelemetryOpticalFlow:
    case SigmaMode::kOpticalFlow: {  // eqs. (15), (16)
      out.sigma = state.sigma;
      out.sigma_dot = -kappa * state.sigma + terms.chi;
      out.sigma_ddot = terms.has_rate ? -kappa * out.sigma_dot + terms.chi_rate : 0.0;
      break;
    }
    case SigmaMode::kSecondOrder: {
      const double w0 = params_.omega0, xi = params_.xi;
      out.sigma = state.sigma;
      out.sigma_dot = state.sigma_dot;
      out.sigma_ddot = -2.0 * xi * w0 * state.sigma_dot - w0 * w0 * state.sigma + terms.chi;
      break;
    }
  }
  return out;
}

SigmaState SigmaFilter::Step(const SigmaState& state, const SigmaMeasurement& m, double dt) const {
  SigmaState next = state;
  if (params_.mode == SigmaMode::kStatic) return next;
  const ChiTerms terms = Terms(state, m);
  switch (params_.mode) {
    case SigmaMode::kSecondOrder: {
      const double w0 = params_.omega0, xi = params_.xi;
      const double sigma_ddot = -2.0 * xi * w0 * state.sigma_dot - w0 * w0 * state.sigma + terms.chi;
      next.sigma = state.sigma + dt * state.sigma_dot;
      next.sigma_dot = state.sigma_dot + dt * sigma_ddot;
      break;
    }
    default:
      next.sigma = state.sigma + dt * (-params_.kappa * state.sigma + terms.chi);
      break;
  }
  if (params_.mode == SigmaMode::kOpticalFlow && m.detected) {
    if (!state.rho_started) {
      next.rho_started = true;  // rho(0) = 0 at the first detection
      next.rho = 0.0;
    }
    next.rho = next.rho - dt * m.phi_perp;  // eq. (16): rho_dot = -phi_perp
  }
  return next;
}

}  // namespace hoverguard
