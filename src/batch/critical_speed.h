#pragma once
// The critical speed of a law in a setting (README, "Safety envelopes"): the stick speed at which
// its collision rate crosses a level (1 %, 50 %), from the sweep's cells at several speeds.
//
// Model: a logistic curve of the collision probability against the speed v,
//   p(v) = 1 / (1 + exp(-(a + b v))),
// fitted by maximum likelihood to the cells' binomial counts (k_j collisions of n_j runs at v_j),
// by Newton's method on the standardised speed u = (v - mean) / sd with a weak ridge penalty
// lambda/2 (a_u^2 + b_u^2), lambda = 0.01, so that separated data (no collision below a speed,
// all above it) still give a finite fit whose crossing lies at the step. The crossing of level q
// is v_q = (logit(q) - a) / b when it lies within [v_min, v_max] of the swept speeds.
// Interval: a seeded parametric bootstrap of the runs within each cell (k*_j ~ Binomial(n_j,
// k_j / n_j)), B refits, the 2.5 % and 97.5 % percentiles of the replicates' crossings
// (percentile interval; a replicate whose curve stays below q over the swept speeds counts as
// +inf, above q as -inf, so a bound beyond the swept speeds is reported as such, never clamped).

#include <cstdint>
#include <string>
#include <vector>

namespace hoverguard {

struct SpeedCount {
  double speed = 0.0;  // [m/s]
  long runs = 0;
  long collisions = 0;
};

struct LogisticFit {
  double a = 0.0, b = 0.0;  // p(v) = 1 / (1 + exp(-(a + b v))), v in m/s
  bool converged = false;
  int iterations = 0;
  double Rate(double v) const;
};

// Throws std::invalid_argument for fewer than two distinct speeds, a cell with runs < 1 or
// collisions outside [0, runs], or a non-finite speed.
LogisticFit FitLogistic(const std::vector<SpeedCount>& cells);

// The crossing of `level` in (0, 1) within [v_min, v_max]; +inf when the curve stays below the
// level there, -inf when above.
double CrossingSpeed(const LogisticFit& fit, double level, double v_min, double v_max);

// How well the logistic curve describes the cells: the deviance against the saturated model,
//   G^2 = 2 sum_j [k_j ln(k_j / (n_j p_j)) + (n_j - k_j) ln((n_j - k_j) / (n_j (1 - p_j)))],
// with J - 2 degrees of freedom (J cells, two parameters), and its p-value P(chi^2_{J-2} >= G^2)
// (NaN with fewer than three cells: nothing to test). A small p-value (< 0.05) says the rate is
// not logistic in v, e.g. one that levels off below 1 at high speed: the fitted crossings then
// misplace the low levels, and the cells' own bracket (EmpiricalCrossing) is the one to read.
struct FitQuality {
  double deviance = 0.0;
  int dof = 0;
  double p_value = 0.0;
  bool Rejected() const { return p_value < 0.05; }  // false for NaN
};
FitQuality LogisticFitQuality(const LogisticFit& fit, const std::vector<SpeedCount>& cells);

// A level's crossing bracketed by the cells alone, without a model: `below`, the largest swept
// speed at and under which every cell's rate k/n is below the level (-inf: the slowest cell
// reaches it); `above`, the smallest swept speed beyond `below` whose rate reaches it (+inf:
// none does).
struct CrossingBracket {
  double below = 0.0, above = 0.0;
};
CrossingBracket EmpiricalCrossing(const std::vector<SpeedCount>& cells, double level);

struct CrossingEstimate {
  double level = 0.0;
  double estimate = 0.0;  // +-inf: not crossed within the swept speeds (see CrossingSpeed)
  double lower = 0.0, upper = 0.0;  // 95 % bootstrap percentile interval; +-inf beyond the speeds
  // "crossed", "not_reached" (below the level at every swept speed), "exceeded" (above it at the
  // lowest swept speed).
  std::string status;
  CrossingBracket cells;  // EmpiricalCrossing of the level
};

struct CriticalSpeeds {
  LogisticFit fit;
  double v_min = 0.0, v_max = 0.0;
  int bootstrap = 0;
  std::uint64_t seed = 0;
  FitQuality quality;
  std::vector<CrossingEstimate> crossings;  // one per level, in order
};

// Fit, crossings and their bootstrap intervals; deterministic in (cells, levels, bootstrap, seed).
CriticalSpeeds EstimateCriticalSpeeds(const std::vector<SpeedCount>& cells,
                                      const std::vector<double>& levels, int bootstrap = 1000,
                                      std::uint64_t seed = 1);

}  // namespace hoverguard
