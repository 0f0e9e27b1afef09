#pragma once
// Numerical check of properties (12)-(14) of a chi function on a grid, used by tests and by
// anyone plugging in their own chi. A grid cannot prove a property; it can refute one, and
// each refutation names the distance where it was found.

#include <string>

#include "control/chi_function.h"

namespace hoverguard {

struct ChiCheckOptions {
  int grid_points = 20000;  // samples on (0, d*) for (12), log-spaced toward 0 and uniform
  int decades = 12;         // decades below d* integrated for (14)
  // (14) holds if the integral over each decade below d* shrinks by at most this factor per
  // decade (a 1/s singularity gives equal decades). s^-p is judged divergent for p >= 0.978.
  double min_decade_ratio = 0.95;
  double derivative_tolerance = 1e-4;  // relative, Derivative() vs central differences
};

struct ChiPropertyReport {
  bool decreasing = false;             // (12): chi strictly decreasing, chi' < 0 on (0, d*)
  bool vanishes_beyond_d_star = false; // (13): chi = 0 on [d*, 10 d*]
  bool integral_diverges = false;      // (14): int_0^{d*} chi = +inf
  bool derivative_consistent = false;  // Derivative() agrees with finite differences of Value()
  std::string failures;                // one line per violated property, with the distance

  bool AllHold() const {
    return decreasing && vanishes_beyond_d_star && integral_diverges && derivative_consistent;
  }
};

ChiPropertyReport CheckChiProperties(const ChiFunction& chi, const ChiCheckOptions& options = {});

}  // namespace hoverguard
