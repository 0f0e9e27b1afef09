#include "src/batch/batch_statistics.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

constexpr double kZ95 = 1.959963984540054;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Wilson's interval in the proportion form (Wilson 1927; Newcombe, Stat. Med. 17 (1998), method 3):
//   (p + z^2/(2n) -+ z sqrt(p (1 - p) / n + z^2 / (4 n^2))) / (1 + z^2 / n),  p = k / n,
// a different arrangement from the count form the implementation uses.
ProportionInterval WilsonByProportion(double k, double n, double z) {
  const double p = k / n, z2 = z * z;
  const double centre = p + z2 / (2 * n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {p, (centre - half) / (1 + z2 / n), (centre + half) / (1 + z2 / n)};
}

void ExpectInterval(const ProportionInterval& actual, const ProportionInterval& expected,
                    double tolerance) {
  EXPECT_NEAR(actual.estimate, expected.estimate, tolerance);
  EXPECT_NEAR(actual.lower, expected.lower, tolerance);
  EXPECT_NEAR(actual.upper, expected.upper, tolerance);
}

TEST(WilsonInterval, MatchesTheClosedFormForZeroOneHalfAndAllOfTen) {
  for (long k : {0L, 1L, 5L, 10L}) {
    SCOPED_TRACE(k);
    ExpectInterval(WilsonInterval(k, 10), WilsonByProportion(k, 10, kZ95), 1e-9);
  }
}

TEST(WilsonInterval, MatchesPublishedValues) {
  // 95 %, 4 decimals: the textbook 0/10, 1/10, 5/10, 10/10, and Newcombe, Stat. Med. 17 (1998),
  // Table I, method 3 (the Wilson score interval): 81/263, 15/148, 0/20, 1/29.
  ExpectInterval(WilsonInterval(0, 10), {0.0, 0.0, 0.2775}, 1e-4);
  ExpectInterval(WilsonInterval(1, 10), {0.1, 0.0179, 0.4042}, 1e-4);
  ExpectInterval(WilsonInterval(5, 10), {0.5, 0.2366, 0.7634}, 1e-4);
  ExpectInterval(WilsonInterval(10, 10), {1.0, 0.7225, 1.0}, 1e-4);
  ExpectInterval(WilsonInterval(81, 263), {81.0 / 263, 0.2553, 0.3662}, 1e-4);
  ExpectInterval(WilsonInterval(15, 148), {15.0 / 148, 0.0624, 0.1605}, 1e-4);
  ExpectInterval(WilsonInterval(0, 20), {0.0, 0.0, 0.1611}, 1e-4);
  ExpectInterval(WilsonInterval(1, 29), {1.0 / 29, 0.0061, 0.1718}, 1e-4);
}

TEST(WilsonInterval, BoundsAreExactAtTheEndsAndTheUpperBoundForNoSuccessesIsZSquaredOverNPlusZSquared) {
  for (long n : {1L, 3L, 10L, 1000L}) {
    SCOPED_TRACE(n);
    const ProportionInterval none = WilsonInterval(0, n);
    EXPECT_EQ(none.estimate, 0.0);
    EXPECT_EQ(none.lower, 0.0);
    EXPECT_NEAR(none.upper, kZ95 * kZ95 / (n + kZ95 * kZ95), 1e-12);
    const ProportionInterval all = WilsonInterval(n, n);
    EXPECT_EQ(all.estimate, 1.0);
    EXPECT_EQ(all.upper, 1.0);
    EXPECT_NEAR(all.lower, n / (n + kZ95 * kZ95), 1e-12);
  }
}

TEST(WilsonInterval, IsSymmetricUnderSwappingSuccessesAndFailures) {
  const ProportionInterval a = WilsonInterval(3, 17), b = WilsonInterval(14, 17);
  EXPECT_NEAR(a.lower, 1 - b.upper, 1e-12);
  EXPECT_NEAR(a.upper, 1 - b.lower, 1e-12);
}

TEST(WilsonInterval, NarrowsWithMoreTrialsAndWidensWithZ) {
  const ProportionInterval small = WilsonInterval(10, 100), large = WilsonInterval(100, 1000);
  EXPECT_LT(large.upper - large.lower, small.upper - small.lower);
  const ProportionInterval z99 = WilsonInterval(10, 100, 2.5758293035489004);
  EXPECT_GT(z99.upper - z99.lower, small.upper - small.lower);
  const ProportionInterval z0 = WilsonInterval(10, 100, 0.0);
  EXPECT_DOUBLE_EQ(z0.lower, 0.1);
  EXPECT_DOUBLE_EQ(z0.upper, 0.1);
}

TEST(WilsonInterval, NoTrialsGiveTheWholeUnitInterval) {
  const ProportionInterval none = WilsonInterval(0, 0);
  EXPECT_EQ(none.estimate, 0.0);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_EQ(none.upper, 1.0);
}

TEST(WilsonInterval, RejectsMoreSuccessesThanTrialsAndNegativeCounts) {
  EXPECT_THROW(WilsonInterval(11, 10), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(1, 0), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(-1, 10), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(0, -1), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(1, 10, -1.0), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(1, 10, kNaN), std::invalid_argument);
}

// Expected values are NumPy's np.percentile(values, p) (method="linear"), worked out by hand with
// h = (n - 1) p / 100 and v[floor h] + (h - floor h) (v[floor h + 1] - v[floor h]).
TEST(Percentile, MatchesNumpyLinearInterpolation) {
  const std::vector<double> one_to_ten = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_DOUBLE_EQ(Percentile(one_to_ten, 50), 5.5);   // h = 4.5
  EXPECT_DOUBLE_EQ(Percentile(one_to_ten, 95), 9.55);  // h = 8.55
  EXPECT_DOUBLE_EQ(Percentile(one_to_ten, 25), 3.25);  // h = 2.25
  EXPECT_DOUBLE_EQ(Percentile(one_to_ten, 0), 1);
  EXPECT_DOUBLE_EQ(Percentile(one_to_ten, 100), 10);
  // NumPy's documentation example: a = [[10, 7, 4], [3, 2, 1]], np.percentile(a, 50) = 3.5.
  EXPECT_DOUBLE_EQ(Percentile({10, 7, 4, 3, 2, 1}, 50), 3.5);
  // Unsorted with an exact rank: sorted 1 3 5 7, p = 30 gives h = 0.9: 1 + 0.9 * 2 = 2.8.
  EXPECT_DOUBLE_EQ(Percentile({7, 1, 5, 3}, 30), 2.8);
  // 15 20 35 40 50, p = 40: h = 1.6: 20 + 0.6 * 15 = 29.
  EXPECT_DOUBLE_EQ(Percentile({15, 20, 35, 40, 50}, 40), 29);
  EXPECT_DOUBLE_EQ(Percentile({-3.5}, 37), -3.5);
  EXPECT_DOUBLE_EQ(Percentile({2, 2, 2}, 63), 2);
}

TEST(Percentile, DoesNotModifyTheCallersValues) {
  const std::vector<double> values = {3, 1, 2};
  std::vector<double> copy = values;
  EXPECT_DOUBLE_EQ(Percentile(copy, 50), 2);
  EXPECT_EQ(copy, values);
}

TEST(Percentile, IsNaNForAnEmptyInputOrANaNValue) {
  EXPECT_TRUE(std::isnan(Percentile({}, 50)));
  EXPECT_TRUE(std::isnan(Percentile({1, kNaN, 3}, 50)));
}

TEST(Percentile, RejectsPOutsideZeroToHundred) {
  EXPECT_THROW(Percentile({1, 2}, -0.1), std::invalid_argument);
  EXPECT_THROW(Percentile({1, 2}, 100.1), std::invalid_argument);
  EXPECT_THROW(Percentile({1, 2}, kNaN), std::invalid_argument);
  EXPECT_THROW(Percentile({}, 101), std::invalid_argument);
}

TEST(Percentile, AgreesWithBruteForceRankInterpolationOnManyInputs) {
  // A sorted arithmetic sequence a + d i: the percentile is exactly a + d h.
  std::vector<double> values;
  for (int i = 0; i < 37; ++i) values.push_back(-2.0 + 0.25 * ((i * 17) % 37));  // a permutation
  for (double p = 0; p <= 100; p += 2.5) {
    EXPECT_NEAR(Percentile(values, p), -2.0 + 0.25 * 36 * p / 100, 1e-12) << p;
  }
}

TEST(Summarise, GivesCountMeanMinMedianP95AndMax) {
  const Summary5 s = Summarise({4, 1, 3, 2, 10, 6, 5, 9, 8, 7});
  EXPECT_EQ(s.count, 10);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.p50, 5.5);
  EXPECT_DOUBLE_EQ(s.p95, 9.55);
  EXPECT_DOUBLE_EQ(s.max, 10);
}

TEST(Summarise, OfOneValueIsThatValue) {
  const Summary5 s = Summarise({0.25});
  EXPECT_EQ(s.count, 1);
  EXPECT_EQ(s.mean, 0.25);
  EXPECT_EQ(s.min, 0.25);
  EXPECT_EQ(s.p50, 0.25);
  EXPECT_EQ(s.p95, 0.25);
  EXPECT_EQ(s.max, 0.25);
}

TEST(Summarise, IsNaNWhenEmptyOrWhenAValueIsNaN) {
  for (const std::vector<double>& values : {std::vector<double>{}, std::vector<double>{1, kNaN}}) {
    const Summary5 s = Summarise(values);
    EXPECT_EQ(s.count, static_cast<long>(values.size()));
    EXPECT_TRUE(std::isnan(s.mean));
    EXPECT_TRUE(std::isnan(s.min));
    EXPECT_TRUE(std::isnan(s.p50));
    EXPECT_TRUE(std::isnan(s.p95));
    EXPECT_TRUE(std::isnan(s.max));
  }
}

TEST(Summarise, MeanDoesNotDependOnTheOrderOfTheValues) {
  std::vector<double> values = {1e16, 1.0, -1e16, 3.0, 0.1, 0.7};
  const double mean = Summarise(values).mean;
  std::vector<double> reversed(values.rbegin(), values.rend());
  EXPECT_EQ(Summarise(reversed).mean, mean);
}

// The exact two-sided McNemar p-value by brute force: the binomial coefficients as exact 64-bit
// integers (Pascal's triangle, exact up to n = 62), the tail summed term by term, doubled.
double McNemarByPascal(int b, int c) {
  const int n = b + c, k = std::min(b, c);
  std::vector<std::uint64_t> row{1};
  for (int m = 1; m <= n; ++m) {
    std::vector<std::uint64_t> next(m + 1, 1);
    for (int i = 1; i < m; ++i) next[i] = row[i - 1] + row[i];
    row = next;
  }
  long double tail = 0;
  for (int i = 0; i <= k; ++i) tail += static_cast<long double>(row[i]);
  return static_cast<double>(std::min<long double>(1, 2 * tail / std::pow(2.0L, n)));
}

// The same for large n: every pmf term from C(n, 0) / 2^n = 2^-n upwards in long double (whose
// range holds 2^-16000).
double McNemarBySummingEveryTerm(long b, long c) {
  const long n = b + c, k = std::min(b, c);
  long double term = std::pow(2.0L, -static_cast<long double>(n)), tail = 0;
  for (long i = 0; i <= k; ++i) {
    tail += term;
    term *= static_cast<long double>(n - i) / static_cast<long double>(i + 1);
  }
  return static_cast<double>(std::min<long double>(1, 2 * tail));
}

TEST(McNemarExactP, MatchesHandValues) {
  // lgamma rounds in the last digits: 1e-14 relative.
  const auto expect = [](long b, long c, double p) { EXPECT_NEAR(McNemarExactP(b, c), p, 1e-14 * p); };
  expect(0, 0, 1.0);             // no discordant pair
  expect(0, 6, 2.0 / 64);        // 2 (1/2)^6
  expect(9, 1, 22.0 / 1024);     // 2 (1 + 10) / 2^10
  expect(2, 5, 58.0 / 128);      // 2 (1 + 7 + 21) / 2^7
  expect(3, 3, 1.0);             // a tie: capped at 1
  expect(0, 1, 1.0);
  expect(0, 10, 2.0 / 1024);
}

TEST(McNemarExactP, AgreesWithExactIntegerBinomialsForEveryPairUpToSixty) {
  for (int b = 0; b <= 30; ++b) {
    for (int c = 0; c <= 30; ++c) {
      const double expected = McNemarByPascal(b, c), actual = McNemarExactP(b, c);
      ASSERT_NEAR(actual, expected, 1e-12 * expected + 1e-300) << b << " " << c;
      EXPECT_EQ(McNemarExactP(c, b), actual);  // symmetric
    }
  }
}

TEST(McNemarExactP, AgreesWithTermByTermSumsForThousandsOfPairs) {
  for (auto [b, c] : {std::pair{400L, 480L}, std::pair{10L, 2000L}, std::pair{0L, 5000L},
                      std::pair{4900L, 5100L}, std::pair{1234L, 1300L}}) {
    const double expected = McNemarBySummingEveryTerm(b, c);
    EXPECT_NEAR(McNemarExactP(b, c), expected, 1e-10 * expected) << b << " " << c;
  }
  // Far in the tail, still finite and positive (no underflow to 0 before ~1e-308).
  EXPECT_GT(McNemarExactP(0, 1000), 0.0);
  EXPECT_NEAR(std::log(McNemarExactP(0, 1000)), std::log(2.0) - 1000 * std::log(2.0), 1e-9);
}

TEST(McNemarExactP, RejectsNegativeCounts) {
  EXPECT_THROW(McNemarExactP(-1, 3), std::invalid_argument);
  EXPECT_THROW(McNemarExactP(3, -1), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
