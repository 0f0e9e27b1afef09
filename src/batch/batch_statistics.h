#pragma once
// Statistics for `hoverguard batch`: a confidence interval for a proportion (the collision rate
// over N Monte Carlo runs) and order statistics of per-run metrics (clearance, time to goal).

#include <vector>

namespace hoverguard {

// A proportion k/n with its confidence interval, all in [0, 1], lower <= estimate <= upper.
struct ProportionInterval {
  double estimate = 0, lower = 0, upper = 0;
};

// Wilson score interval (E. B. Wilson, "Probable inference, the law of succession, and
// statistical inference", JASA 22 (1927); Brown, Cai & DasGupta, Stat. Sci. 16 (2001), eq. (4))
// for k successes in n trials at the normal quantile z (1.959963984540054 for 95 %):
//   centre = (k + z^2/2) / (n + z^2),  half = z sqrt(k (n - k) / n + z^2/4) / (n + z^2).
// Unlike the Wald interval it stays inside [0, 1] and is not degenerate for k = 0 or k = n
// (0 of 10: [0, z^2/(n + z^2)] = [0, 0.2775]). n = 0 gives {0, 0, 1}.
// Throws std::invalid_argument when n < 0, k < 0, k > n, or z is not finite and >= 0.
ProportionInterval WilsonInterval(long k, long n, double z = 1.959963984540054);

// Exact two-sided McNemar test (McNemar, Psychometrika 12 (1947); its exact, binomial form) for
// paired binary outcomes: b pairs where only A had the event, c where only B had it. Under the
// null hypothesis (both laws equally likely to collide) each of the n = b + c discordant pairs
// falls either way with probability 1/2, so
//   p = min(1, 2 sum_{i=0}^{min(b,c)} C(n, i) / 2^n),
// the doubled smaller binomial tail; n = 0 gives 1. The terms are summed from i = min(b, c) down,
// each from the previous by C(n, i-1) = C(n, i) i / (n - i + 1), the first from lgamma, so no
// n overflows or underflows (relative error: lgamma's rounding, ~1e-13 at n = 1e3, ~1e-9 at 1e6).
// Throws std::invalid_argument when b < 0 or c < 0.
double McNemarExactP(long b, long c);

// Percentile p in [0, 100] of `values`, interpolating linearly between the closest ranks: with the
// values sorted ascending as v_0..v_{n-1} and h = (n - 1) p / 100, v_floor(h) + (h - floor(h))
// (v_floor(h)+1 - v_floor(h)); NumPy's default method ("linear", Hyndman & Fan type 7). NaN for an
// empty input or when any value is NaN (as NumPy). Throws std::invalid_argument for p outside
// [0, 100] or NaN. Takes a copy: the caller's vector is not modified.
double Percentile(std::vector<double> values, double p);

// Count, mean, min, median (p50), p95 and max of `values` (percentiles as Percentile above), for
// batch reports. Every double field is NaN when count = 0, and when any value is NaN (count is
// still the number of values).
struct Summary5 {
  long count = 0;
  double mean = 0, min = 0, p50 = 0, p95 = 0, max = 0;
};
Summary5 Summarise(const std::vector<double>& values);

}  // namespace hoverguard
