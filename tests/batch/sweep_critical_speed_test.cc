// The critical-speed estimator (src/batch/critical_speed.h): the logistic fit against analytic
// crossings, separated and empty data, and the bootstrap interval's coverage on synthetic binomial
// data with a known curve (fixed seed): an interval too narrow or too wide fails.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "src/batch/critical_speed.h"

namespace hoverguard {
namespace {

double TrueRate(double a, double b, double v) { return 1.0 / (1.0 + std::exp(-(a + b * v))); }

TEST(CriticalSpeed, FitRecoversAKnownCurveAndItsCrossings) {
  // p(v) = 1 / (1 + exp(-(-8 + 2 v))): 50 % at 4 m/s, 1 % at (logit(0.01) + 8) / 2 = 1.7024 m/s.
  std::vector<SpeedCount> cells;
  for (double v = 1.0; v <= 7.0; v += 1.0) {
    const long n = 100000;
    cells.push_back({v, n, std::lround(n * TrueRate(-8, 2, v))});
  }
  const LogisticFit fit = FitLogistic(cells);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.a, -8.0, 0.02);
  EXPECT_NEAR(fit.b, 2.0, 0.005);
  const double v01 = (std::log(0.01 / 0.99) + 8.0) / 2.0;
  EXPECT_NEAR(CrossingSpeed(fit, 0.5, 1, 7), 4.0, 0.005);
  EXPECT_NEAR(CrossingSpeed(fit, 0.01, 1, 7), v01, 0.01);
  const CriticalSpeeds cs = EstimateCriticalSpeeds(cells, {0.01, 0.5}, 200, 3);
  ASSERT_EQ(cs.crossings.size(), 2u);
  EXPECT_EQ(cs.crossings[1].status, "crossed");
  EXPECT_LT(cs.crossings[1].lower, 4.0);
  EXPECT_GT(cs.crossings[1].upper, 4.0);
  EXPECT_LT(cs.crossings[1].upper - cs.crossings[1].lower, 0.05);  // 7e5 runs: a narrow interval
}

TEST(CriticalSpeed, SeparatedDataCrossAtTheStep) {
  // No collision up to 4 m/s, every run collides from 5 m/s: the MLE is infinite; the ridge keeps
  // the fit finite and the 50 % crossing between the two speeds.
  std::vector<SpeedCount> cells = {{2, 50, 0}, {3, 50, 0}, {4, 50, 0}, {5, 50, 50}, {6, 50, 50}};
  const CriticalSpeeds cs = EstimateCriticalSpeeds(cells, {0.5}, 100, 1);
  EXPECT_GT(cs.crossings[0].estimate, 4.0);
  EXPECT_LT(cs.crossings[0].estimate, 5.0);
  EXPECT_GE(cs.crossings[0].lower, 4.0);
  EXPECT_LE(cs.crossings[0].upper, 5.0);
}

TEST(CriticalSpeed, NoCollisionIsNotReachedAndAllCollidedIsExceeded) {
  const CriticalSpeeds none = EstimateCriticalSpeeds({{1, 40, 0}, {2, 40, 0}, {3, 40, 0}}, {0.01}, 50, 1);
  EXPECT_EQ(none.crossings[0].status, "not_reached");
  EXPECT_EQ(none.crossings[0].estimate, INFINITY);
  EXPECT_EQ(none.crossings[0].upper, INFINITY);
  const CriticalSpeeds all = EstimateCriticalSpeeds({{1, 40, 40}, {2, 40, 40}}, {0.5}, 50, 1);
  EXPECT_EQ(all.crossings[0].status, "exceeded");
  EXPECT_EQ(all.crossings[0].lower, -INFINITY);
}

TEST(CriticalSpeed, SameInputsAndSeedGiveTheSameInterval) {
  const std::vector<SpeedCount> cells = {{2, 30, 1}, {4, 30, 8}, {6, 30, 20}, {8, 30, 29}};
  const CriticalSpeeds a = EstimateCriticalSpeeds(cells, {0.5}, 300, 9);
  const CriticalSpeeds b = EstimateCriticalSpeeds(cells, {0.5}, 300, 9);
  EXPECT_EQ(a.crossings[0].lower, b.crossings[0].lower);
  EXPECT_EQ(a.crossings[0].upper, b.crossings[0].upper);
}

// Coverage: 300 synthetic sweeps of the curve above (speeds 2..6 m/s, 60 runs each), each with
// its 95 % interval of the 50 % crossing from 300 bootstrap refits. The interval must hold the
// true 4 m/s in 88-99 % of them (binomial sd of the coverage at 95 %: 1.3 %): halving the
// interval's width gives ~70 %, and a [min, max] of the replicates ~100 %.
TEST(CriticalSpeed, BootstrapIntervalCoversTheTrueCrossing) {
  std::mt19937_64 rng(2026);
  int covered = 0, covered_1pct = 0;
  const int datasets = 300;
  const double v01 = (std::log(0.01 / 0.99) + 8.0) / 2.0;
  for (int d = 0; d < datasets; ++d) {
    std::vector<SpeedCount> cells;
    for (double v = 1.0; v <= 6.0; v += 1.0) {
      std::binomial_distribution<long> draw(60, TrueRate(-8, 2, v));
      cells.push_back({v, 60, draw(rng)});
    }
    const CriticalSpeeds cs = EstimateCriticalSpeeds(cells, {0.01, 0.5}, 300, 100 + d);
    covered += cs.crossings[1].lower <= 4.0 && 4.0 <= cs.crossings[1].upper;
    covered_1pct += cs.crossings[0].lower <= v01 && v01 <= cs.crossings[0].upper;
  }
  const double coverage = static_cast<double>(covered) / datasets;
  std::printf("coverage of the 50%% crossing %.3f, of the 1%% crossing %.3f\n", coverage,
              static_cast<double>(covered_1pct) / datasets);
  EXPECT_GE(coverage, 0.88);
  EXPECT_LE(coverage, 0.99);
  const double coverage_1pct = static_cast<double>(covered_1pct) / datasets;
  EXPECT_GE(coverage_1pct, 0.85);  // the tail crossing: fewer collisions near it
  EXPECT_LE(coverage_1pct, 0.995);
}

TEST(CriticalSpeed, BadInputIsRefused) {
  EXPECT_THROW(FitLogistic({{1, 10, 1}}), std::invalid_argument);           // one speed
  EXPECT_THROW(FitLogistic({{1, 10, 11}, {2, 10, 1}}), std::invalid_argument);  // k > n
  EXPECT_THROW(FitLogistic({{1, 0, 0}, {2, 10, 1}}), std::invalid_argument);    // no runs
  EXPECT_THROW(EstimateCriticalSpeeds({{1, 10, 1}, {2, 10, 5}}, {1.0}), std::invalid_argument);
}

TEST(CriticalSpeed, TheDevianceTestKeepsALogisticCurveAndRejectsAPlateau) {
  // Counts at their expectation under p(v) = 1 / (1 + exp(-(-8 + 2 v))), rounded (0.5 of 200 at
  // 1 m/s becomes 0): only the rounding and the ridge are left, G^2 = 2.06 on 5 dof, p = 0.84.
  std::vector<SpeedCount> logistic;
  for (double v = 1.0; v <= 7.0; v += 1.0) logistic.push_back({v, 200, std::lround(200 * TrueRate(-8, 2, v))});
  const CriticalSpeeds kept = EstimateCriticalSpeeds(logistic, {0.01, 0.5}, 20, 1);
  EXPECT_EQ(kept.quality.dof, 5);
  EXPECT_LT(kept.quality.deviance, 3.0);
  EXPECT_GT(kept.quality.p_value, 0.5);
  EXPECT_FALSE(kept.quality.Rejected());
  // A rate that levels off at 30 % (the envelope's cbf_composite at density 0.01: 0, 0, 23, 51,
  // 59 of 200 at 2-10 m/s): no logistic curve through (0, 1) fits it.
  const std::vector<SpeedCount> plateau = {{2, 200, 0}, {4, 200, 0}, {6, 200, 23}, {8, 200, 51}, {10, 200, 59}};
  const CriticalSpeeds rejected = EstimateCriticalSpeeds(plateau, {0.01, 0.5}, 20, 1);
  EXPECT_EQ(rejected.quality.dof, 3);
  EXPECT_LT(rejected.quality.p_value, 1e-3);
  EXPECT_TRUE(rejected.quality.Rejected());
  // The deviance by hand: 2 sum k ln(k / (n p)) + (n - k) ln((n - k) / (n (1 - p))).
  double g2 = 0;
  for (const SpeedCount& c : plateau) {
    const double p = rejected.fit.Rate(c.speed), n = c.runs, k = c.collisions;
    g2 += 2 * ((k > 0 ? k * std::log(k / (n * p)) : 0) + (n - k) * std::log((n - k) / (n * (1 - p))));
  }
  EXPECT_NEAR(rejected.quality.deviance, g2, 1e-9 * g2);
  // chi^2 with 3 dof: P(X >= x) = erfc(sqrt(x / 2)) + sqrt(2 x / pi) exp(-x / 2).
  const double x = rejected.quality.deviance;
  EXPECT_NEAR(rejected.quality.p_value,
              std::erfc(std::sqrt(x / 2)) + std::sqrt(2 * x / M_PI) * std::exp(-x / 2), 1e-12);
  // The cells bracket the 1 % crossing between 4 m/s (0/200) and 6 m/s (11.5 %); 50 % is never
  // reached.
  EXPECT_EQ(rejected.crossings[0].cells.below, 4.0);
  EXPECT_EQ(rejected.crossings[0].cells.above, 6.0);
  EXPECT_EQ(rejected.crossings[1].cells.below, 10.0);
  EXPECT_EQ(rejected.crossings[1].cells.above, INFINITY);
  // Two cells: nothing to test.
  EXPECT_TRUE(std::isnan(EstimateCriticalSpeeds({{1, 10, 0}, {2, 10, 5}}, {0.5}, 5, 1).quality.p_value));
}

TEST(CriticalSpeed, TheCellsBracketTakesTheSpeedsInOrderAndStopsAtTheFirstCellThatReachesTheLevel) {
  // Listed out of order; 8 m/s reaches 50 %, 10 m/s falls back below it: the bracket is (6, 8].
  const std::vector<SpeedCount> cells = {{10, 10, 4}, {6, 10, 2}, {8, 10, 5}, {2, 10, 0}};
  const CrossingBracket b = EmpiricalCrossing(cells, 0.5);
  EXPECT_EQ(b.below, 6.0);
  EXPECT_EQ(b.above, 8.0);
  const CrossingBracket first = EmpiricalCrossing(cells, 0.0001);  // 0/10 at 2 m/s is below it
  EXPECT_EQ(first.below, 2.0);
  EXPECT_EQ(first.above, 6.0);
  EXPECT_EQ(EmpiricalCrossing({{3, 4, 4}}, 0.5).below, -INFINITY);
}

}  // namespace
}  // namespace hoverguard
