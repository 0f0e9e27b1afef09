#include "src/batch/critical_speed.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include <boost/math/special_functions/gamma.hpp>

namespace hoverguard {
namespace {

constexpr double kRidge = 0.01;
constexpr double kInf = std::numeric_limits<double>::infinity();

double Sigmoid(double x) { return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }

// Penalised log-likelihood in the standardised coordinates.
double Objective(const std::vector<SpeedCount>& c, const std::vector<double>& u, double a, double b) {
  double l = -0.5 * kRidge * (a * a + b * b);
  for (std::size_t j = 0; j < c.size(); ++j) {
    const double eta = a + b * u[j];
    // k log p + (n - k) log(1 - p), with log p = -log(1 + e^-eta)
    const double log_p = -std::log1p(std::exp(-std::abs(eta))) + std::min(eta, 0.0);
    const double log_q = -std::log1p(std::exp(-std::abs(eta))) + std::min(-eta, 0.0);
    l += c[j].collisions * log_p + (c[j].runs - c[j].collisions) * log_q;
  }
  return l;
}

}  // namespace

double LogisticFit::Rate(double v) const { return Sigmoid(a + b * v); }

LogisticFit FitLogistic(const std::vector<SpeedCount>& cells) {
  std::set<double> speeds;
  double sum = 0.0, weight = 0.0;
  for (const SpeedCount& c : cells) {
    if (!std::isfinite(c.speed)) throw std::invalid_argument("FitLogistic: a speed is not finite");
    if (c.runs < 1 || c.collisions < 0 || c.collisions > c.runs) {
      throw std::invalid_argument("FitLogistic: cell at " + std::to_string(c.speed) + " m/s has " +
                                  std::to_string(c.collisions) + " collisions of " +
                                  std::to_string(c.runs) + " runs");
    }
    speeds.insert(c.speed);
    sum += c.speed * c.runs;
    weight += c.runs;
  }
  if (speeds.size() < 2) throw std::invalid_argument("FitLogistic: fewer than two distinct speeds");
  const double mean = sum / weight;
  double var = 0.0;
  for (const SpeedCount& c : cells) var += c.runs * (c.speed - mean) * (c.speed - mean);
  const double sd = std::sqrt(var / weight);
  std::vector<double> u;
  for (const SpeedCount& c : cells) u.push_back((c.speed - mean) / sd);

  double a = 0.0, b = 0.0;
  LogisticFit fit;
  double current = Objective(cells, u, a, b);
  for (int it = 1; it <= 200; ++it) {
    double ga = -kRidge * a, gb = -kRidge * b;
    double haa = kRidge, hab = 0.0, hbb = kRidge;  // minus the Hessian
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const double p = Sigmoid(a + b * u[j]);
      const double r = cells[j].collisions - cells[j].runs * p;
      const double w = cells[j].runs * p * (1.0 - p);
      ga += r;
      gb += r * u[j];
      haa += w;
      hab += w * u[j];
      hbb += w * u[j] * u[j];
    }
    const double det = haa * hbb - hab * hab;
    double da = (hbb * ga - hab * gb) / det, db = (haa * gb - hab * ga) / det;
    double step = 1.0, next = Objective(cells, u, a + da, b + db);
    while (next < current && step > 1e-10) {  // halve until the objective does not decrease
      step *= 0.5;
      next = Objective(cells, u, a + step * da, b + step * db);
    }
    a += step * da;
    b += step * db;
    const bool small = std::abs(step * da) + std::abs(step * db) < 1e-10;
    current = next;
    fit.iterations = it;
    if (small) {
      fit.converged = true;
      break;
    }
  }
  fit.a = a - b * mean / sd;
  fit.b = b / sd;
  return fit;
}

double CrossingSpeed(const LogisticFit& fit, double level, double v_min, double v_max) {
  const double logit = std::log(level / (1.0 - level));
  if (fit.b != 0.0) {
    const double v = (logit - fit.a) / fit.b;
    if (v >= v_min && v <= v_max) return v;
  }
  return fit.Rate(0.5 * (v_min + v_max)) < level ? kInf : -kInf;
}

FitQuality LogisticFitQuality(const LogisticFit& fit, const std::vector<SpeedCount>& cells) {
  FitQuality q;
  // k ln(k / m) with 0 ln 0 = 0.
  const auto term = [](double k, double m) { return k > 0 ? k * std::log(k / m) : 0.0; };
  for (const SpeedCount& c : cells) {
    const double p = fit.Rate(c.speed), n = static_cast<double>(c.runs);
    const double k = static_cast<double>(c.collisions);
    q.deviance += 2.0 * (term(k, n * p) + term(n - k, n * (1.0 - p)));
  }
  q.dof = static_cast<int>(cells.size()) - 2;
  q.p_value = q.dof >= 1 ? boost::math::gamma_q(0.5 * q.dof, 0.5 * std::max(0.0, q.deviance))
                         : std::numeric_limits<double>::quiet_NaN();
  return q;
}

CrossingBracket EmpiricalCrossing(const std::vector<SpeedCount>& cells, double level) {
  std::vector<SpeedCount> sorted = cells;
  std::sort(sorted.begin(), sorted.end(),
            [](const SpeedCount& x, const SpeedCount& y) { return x.speed < y.speed; });
  CrossingBracket b{-kInf, kInf};
  for (const SpeedCount& c : sorted) {
    if (static_cast<double>(c.collisions) >= level * static_cast<double>(c.runs)) {
      b.above = c.speed;
      break;
    }
    b.below = c.speed;
  }
  return b;
}

CriticalSpeeds EstimateCriticalSpeeds(const std::vector<SpeedCount>& cells,
                                      const std::vector<double>& levels, int bootstrap,
                                      std::uint64_t seed) {
  for (double q : levels) {
    if (!(q > 0.0 && q < 1.0)) throw std::invalid_argument("EstimateCriticalSpeeds: level not in (0, 1)");
  }
  if (bootstrap < 1) throw std::invalid_argument("EstimateCriticalSpeeds: bootstrap < 1");
  CriticalSpeeds out;
  out.fit = FitLogistic(cells);
  out.quality = LogisticFitQuality(out.fit, cells);
  out.bootstrap = bootstrap;
  out.seed = seed;
  out.v_min = out.v_max = cells.front().speed;
  for (const SpeedCount& c : cells) {
    out.v_min = std::min(out.v_min, c.speed);
    out.v_max = std::max(out.v_max, c.speed);
  }
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> replicates(levels.size());
  std::vector<SpeedCount> resampled = cells;
  for (int r = 0; r < bootstrap; ++r) {
    for (std::size_t j = 0; j < cells.size(); ++j) {
      std::binomial_distribution<long> draw(cells[j].runs,
                                            static_cast<double>(cells[j].collisions) / cells[j].runs);
      resampled[j].collisions = draw(rng);
    }
    const LogisticFit fit = FitLogistic(resampled);
    for (std::size_t l = 0; l < levels.size(); ++l) {
      replicates[l].push_back(CrossingSpeed(fit, levels[l], out.v_min, out.v_max));
    }
  }
  for (std::size_t l = 0; l < levels.size(); ++l) {
    CrossingEstimate e;
    e.level = levels[l];
    e.estimate = CrossingSpeed(out.fit, levels[l], out.v_min, out.v_max);
    e.status = std::isfinite(e.estimate) ? "crossed" : e.estimate > 0 ? "not_reached" : "exceeded";
    e.cells = EmpiricalCrossing(cells, levels[l]);
    std::vector<double>& v = replicates[l];
    std::sort(v.begin(), v.end());
    // Percentile (batch_statistics.h) interpolates; with infinities take the order statistics.
    const auto order = [&](double p) {
      const double h = (v.size() - 1) * p;
      const std::size_t lo = static_cast<std::size_t>(std::floor(h));
      const std::size_t hi = std::min(lo + 1, v.size() - 1);
      if (!std::isfinite(v[lo]) || !std::isfinite(v[hi])) return h - lo < 0.5 ? v[lo] : v[hi];
      return v[lo] + (h - lo) * (v[hi] - v[lo]);
    };
    e.lower = order(0.025);
    e.upper = order(0.975);
    out.crossings.push_back(e);
  }
  return out;
}

}  // namespace hoverguard
