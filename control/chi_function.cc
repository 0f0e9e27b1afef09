#include "control/chi_function.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {

double ChiFunction::Inverse(double y) const {
  RequirePositive("chi.inverse argument", y);
  // chi decreases strictly on (0, d*) from +inf to 0 (12)-(14): bisect on [lo, d*].
  double hi = ActivationDistance();
  double lo = hi;
  while (Value(lo) < y) {
    lo *= 0.5;
    if (lo < 1e-300) throw std::domain_error("chi.inverse: chi does not reach " + FormatValue(y));
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (Value(mid) >= y ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void PiecewiseChi::Params::Validate(const std::string& path) const {
  RequirePositive(path + ".kappa_star", kappa_star);
  RequirePositive(path + ".d_star", d_star);
}

PiecewiseChi::PiecewiseChi(const Params& params) : params_(params) { params_.Validate("chi"); }

double PiecewiseChi::Value(double s) const {
  const double ks = params_.kappa_star, ds = params_.d_star;
  if (s <= 0.0) return std::numeric_limits<double>::infinity();
  if (s <= 0.5 * ds) return ks * ds * ds / (4.0 * s);
  if (s <= ds) return ks * (ds - s);
  return 0.0;
}

double PiecewiseChi::Derivative(double s) const {
  const double ks = params_.kappa_star, ds = params_.d_star;
  if (s <= 0.0) return -std::numeric_limits<double>::infinity();
  if (s <= 0.5 * ds) return -ks * ds * ds / (4.0 * s * s);
  if (s <= ds) return -ks;
  return 0.0;
}

double PiecewiseChi::SecondDerivative(double s) const {
  const double ks = params_.kappa_star, ds = params_.d_star;
  if (s <= 0.0) return std::numeric_limits<double>::infinity();
  if (s <= 0.5 * ds) return ks * ds * ds / (2.0 * s * s * s);
  return 0.0;
}

double PiecewiseChi::Inverse(double y) const {
  RequirePositive("chi.inverse argument", y);
  const double ks = params_.kappa_star, ds = params_.d_star;
  if (y >= 0.5 * ks * ds) return ks * ds * ds / (4.0 * y);  // 1/s branch
  return ds - y / ks;                                       // linear branch
}

}  // namespace hoverguard
