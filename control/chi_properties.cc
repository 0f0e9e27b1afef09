#include "control/chi_properties.h"

#include <cmath>
#include <vector>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

// Grid on (0, d*): log-spaced over `decades` decades below d*, merged with a uniform grid.
std::vector<double> SampleGrid(double d_star, int points, int decades) {
  std::vector<double> grid;
  grid.reserve(points);
  const int half = points / 2;
  for (int i = 0; i < half; ++i) {
    const double u = -decades + decades * static_cast<double>(i) / half;
    grid.push_back(d_star * std::pow(10.0, u));
  }
  for (int i = 1; i < points - half; ++i) {
    const double s = d_star * static_cast<double>(i) / (points - half);
    if (s > grid.back()) grid.push_back(s);
  }
  return grid;
}

// int_a^b chi(s) ds by composite Simpson in u = ln s (chi(e^u) e^u is smooth for 1/s^p).
double IntegrateLog(const ChiFunction& chi, double a, double b, int intervals = 400) {
  const double ua = std::log(a), ub = std::log(b), h = (ub - ua) / intervals;
  double sum = 0.0;
  for (int i = 0; i <= intervals; ++i) {
    const double s = std::exp(ua + i * h);
    const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += weight * chi.Value(s) * s;
  }
  return sum * h / 3.0;
}

}  // namespace

ChiPropertyReport CheckChiProperties(const ChiFunction& chi, const ChiCheckOptions& options) {
  ChiPropertyReport report;
  const double d_star = chi.ActivationDistance();
  RequirePositive("chi.d_star", d_star);
  const std::vector<double> grid = SampleGrid(d_star, options.grid_points, options.decades);

  // (12) chi' < 0 and chi strictly decreasing between grid samples.
  report.decreasing = true;
  for (std::size_t i = 0; i < grid.size() && report.decreasing; ++i) {
    const double s = grid[i];
    const bool slope_negative = chi.Derivative(s) < 0.0;
    const bool value_drops = i + 1 == grid.size() || chi.Value(grid[i + 1]) < chi.Value(s);
    if (!slope_negative || !value_drops) {
      report.decreasing = false;
      report.failures += "(12) chi is not strictly decreasing at d = " + FormatValue(s) + "\n";
    }
  }

  // (13) chi = 0 beyond d*.
  report.vanishes_beyond_d_star = true;
  for (int i = 0; i <= 1000 && report.vanishes_beyond_d_star; ++i) {
    const double s = d_star * (1.0 + 9.0 * i / 1000.0);
    if (chi.Value(s) != 0.0) {
      report.vanishes_beyond_d_star = false;
      report.failures += "(13) chi(" + FormatValue(s) + ") = " + FormatValue(chi.Value(s)) +
                         " but d* = " + FormatValue(d_star) + "\n";
    }
  }

  // (14) the integral of each decade below d* must not shrink geometrically.
  std::vector<double> decade_integrals;
  for (int k = 0; k < options.decades; ++k) {
    const double b = d_star * std::pow(10.0, -k), a = b / 10.0;
    decade_integrals.push_back(IntegrateLog(chi, a, b));
  }
  report.integral_diverges = decade_integrals.back() > 0.0;
  const int tail = options.decades / 2;  // judge the asymptotic decades only
  for (int k = options.decades - tail; k < options.decades && report.integral_diverges; ++k) {
    const double ratio = decade_integrals[k] / decade_integrals[k - 1];
    if (!(ratio >= options.min_decade_ratio)) {
      report.integral_diverges = false;
      report.failures += "(14) int chi over (" + FormatValue(d_star * std::pow(10.0, -k - 1)) +
                         ", " + FormatValue(d_star * std::pow(10.0, -k)) + ") shrinks by " +
                         FormatValue(ratio) + " per decade: the integral to 0 is finite\n";
    }
  }

  // Derivative() against central differences of Value(), away from kinks.
  report.derivative_consistent = true;
  for (std::size_t i = 0; i < grid.size() && report.derivative_consistent; i += 97) {
    const double s = grid[i], h = 1e-6 * s;
    const double numeric = (chi.Value(s + h) - chi.Value(s - h)) / (2.0 * h);
    const double analytic = chi.Derivative(s);
    const double left = (chi.Value(s) - chi.Value(s - h)) / h;
    const double right = (chi.Value(s + h) - chi.Value(s)) / h;
    const bool kink = std::abs(left - right) > 1e-3 * (std::abs(left) + std::abs(right) + 1e-12);
    if (!kink && std::abs(numeric - analytic) >
                     options.derivative_tolerance * (std::abs(numeric) + std::abs(analytic) + 1e-12)) {
      report.derivative_consistent = false;
      report.failures += "Derivative(" + FormatValue(s) + ") = " + FormatValue(analytic) +
                         " but finite differences give " + FormatValue(numeric) + "\n";
    }
  }
  return report;
}

}  // namespace hoverguard
