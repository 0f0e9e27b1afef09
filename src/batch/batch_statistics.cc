#include "src/batch/batch_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hoverguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool AnyNaN(const std::vector<double>& values) {
  return std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); });
}

// Percentile of values already sorted ascending, none NaN, not empty; p checked by the caller.
double SortedPercentile(const std::vector<double>& sorted, double p) {
  const double h = static_cast<double>(sorted.size() - 1) * p / 100.0;
  const double lo_rank = std::floor(h);
  const auto lo = static_cast<std::size_t>(lo_rank);
  const double frac = h - lo_rank;
  if (frac == 0.0 || lo + 1 >= sorted.size()) return sorted[lo];
  const double a = sorted[lo], b = sorted[lo + 1];
  if (a == b) return a;  // also keeps +-inf ties from producing inf - inf
  return a + frac * (b - a);
}

}  // namespace

ProportionInterval WilsonInterval(long k, long n, double z) {
  if (n < 0 || k < 0 || k > n) {
    std::ostringstream message;
    message << "WilsonInterval: k = " << k << ", n = " << n << ": must have 0 <= k <= n";
    throw std::invalid_argument(message.str());
  }
  if (!std::isfinite(z) || z < 0) {
    std::ostringstream message;
    message << "WilsonInterval: z = " << z << ": must be finite and >= 0";
    throw std::invalid_argument(message.str());
  }
  if (n == 0) return {0.0, 0.0, 1.0};
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  const double z2 = z * z;
  // Wilson (1927); Brown, Cai & DasGupta (2001) eq. (4), written in counts:
  //   centre = (k + z^2/2) / (n + z^2),  half = z sqrt(k (n - k) / n + z^2 / 4) / (n + z^2).
  const double denominator = nd + z2;
  const double centre = (kd + 0.5 * z2) / denominator;
  const double half = z * std::sqrt(kd * (nd - kd) / nd + 0.25 * z2) / denominator;
  ProportionInterval interval;
  interval.estimate = kd / nd;
  // For k = 0 (k = n) the lower (upper) bound is exactly 0 (1); rounding would leave +-1e-17.
  interval.lower = k == 0 ? 0.0 : std::clamp(centre - half, 0.0, interval.estimate);
  interval.upper = k == n ? 1.0 : std::clamp(centre + half, interval.estimate, 1.0);
  return interval;
}

double McNemarExactP(long b, long c) {
  if (b < 0 || c < 0) {
    std::ostringstream message;
    message << "McNemarExactP: b = " << b << ", c = " << c << ": must be >= 0";
    throw std::invalid_argument(message.str());
  }
  const long n = b + c, k = std::min(b, c);
  if (n == 0) return 1.0;
  const double nd = static_cast<double>(n);
  // log(C(n, k) / 2^n), then the tail sum_{i <= k} C(n, i) / C(n, k), the ratios <= 1 shrinking
  // geometrically below n/2: stop once a term no longer changes the sum.
  const double log_term_k = std::lgamma(nd + 1.0) - std::lgamma(static_cast<double>(k) + 1.0) -
                            std::lgamma(nd - static_cast<double>(k) + 1.0) - nd * std::log(2.0);
  double ratio = 1.0, sum = 1.0;
  for (long i = k; i > 0; --i) {
    ratio *= static_cast<double>(i) / static_cast<double>(n - i + 1);
    if (ratio < 1e-17 * sum) break;
    sum += ratio;
  }
  return std::min(1.0, 2.0 * std::exp(log_term_k) * sum);
}

double Percentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) {
    std::ostringstream message;
    message << "Percentile: p = " << p << ": must be in [0, 100]";
    throw std::invalid_argument(message.str());
  }
  if (values.empty() || AnyNaN(values)) return kNaN;
  std::sort(values.begin(), values.end());
  return SortedPercentile(values, p);
}

Summary5 Summarise(const std::vector<double>& values) {
  Summary5 summary;
  summary.count = static_cast<long>(values.size());
  if (values.empty() || AnyNaN(values)) {
    summary.mean = summary.min = summary.p50 = summary.p95 = summary.max = kNaN;
    return summary;
  }
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  // Summed in sorted order, so the mean does not depend on the order the runs finished in
  // (and so on the number of threads): floating-point addition is not associative.
  double sum = 0.0;
  for (double v : sorted) sum += v;
  summary.mean = sum / static_cast<double>(sorted.size());
  summary.min = sorted.front();
  summary.max = sorted.back();
  summary.p50 = SortedPercentile(sorted, 50.0);
  summary.p95 = SortedPercentile(sorted, 95.0);
  return summary;
}

}  // namespace hoverguard
