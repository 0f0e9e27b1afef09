#include "control/chi_function.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

TEST(PiecewiseChi, MatchesEquation18OnEachBranch) {
  const PiecewiseChi chi({16.0, 10.0});
  EXPECT_DOUBLE_EQ(chi.Value(2.0), 16.0 * 100.0 / 8.0);  // kappa* d*^2 / (4 s)
  EXPECT_DOUBLE_EQ(chi.Value(5.0), 80.0);                // both branches meet at d*/2
  EXPECT_DOUBLE_EQ(chi.Value(7.5), 40.0);                // kappa* (d* - s)
  EXPECT_DOUBLE_EQ(chi.Value(10.0), 0.0);
  EXPECT_DOUBLE_EQ(chi.Value(12.0), 0.0);
  EXPECT_TRUE(std::isinf(chi.Value(0.0)));
}

TEST(PiecewiseChi, IsContinuouslyDifferentiableAtHalfDStar) {
  const PiecewiseChi chi({16.0, 10.0});
  const double h = 1e-9;
  EXPECT_NEAR(chi.Value(5.0 - h), chi.Value(5.0 + h), 1e-6);
  EXPECT_NEAR(chi.Derivative(5.0 - h), chi.Derivative(5.0 + h), 1e-6);
  EXPECT_DOUBLE_EQ(chi.Derivative(5.0), -16.0);
}

TEST(PiecewiseChi, DerivativesMatchFiniteDifferences) {
  const PiecewiseChi chi({80.0, 1.0});
  for (double s : {0.05, 0.2, 0.45, 0.6, 0.9}) {
    const double h = 1e-6 * s;
    EXPECT_NEAR(chi.Derivative(s), (chi.Value(s + h) - chi.Value(s - h)) / (2 * h),
                1e-5 * std::abs(chi.Derivative(s)));
    EXPECT_NEAR(chi.SecondDerivative(s),
                (chi.Derivative(s + h) - chi.Derivative(s - h)) / (2 * h),
                1e-4 * (std::abs(chi.SecondDerivative(s)) + 1.0));
  }
}

// Section V: d_e = chi^{-1}(kappa eta) with kappa = 8 gives 7.5, 5, 3.33 and 2.5 m for
// eta = 5, 10, 15, 20 m/s.
TEST(PiecewiseChi, InverseGivesSectionVEquilibria) {
  const PiecewiseChi chi({16.0, 10.0});
  EXPECT_DOUBLE_EQ(chi.Inverse(8.0 * 5.0), 7.5);
  EXPECT_DOUBLE_EQ(chi.Inverse(8.0 * 10.0), 5.0);
  EXPECT_NEAR(chi.Inverse(8.0 * 15.0), 10.0 / 3.0, 1e-14);
  EXPECT_DOUBLE_EQ(chi.Inverse(8.0 * 20.0), 2.5);
  // Simulation 2 case 2, sigma = chi(d) with kappa* = 2: the same equilibria from chi^{-1}(eta).
  const PiecewiseChi static_chi({2.0, 10.0});
  EXPECT_DOUBLE_EQ(static_chi.Inverse(5.0), 7.5);
  EXPECT_NEAR(static_chi.Inverse(15.0), 10.0 / 3.0, 1e-14);
}

class ScaledChi final : public ChiFunction {  // uses the base-class bisection Inverse()
 public:
  double Value(double d) const override { return inner_.Value(d); }
  double Derivative(double d) const override { return inner_.Derivative(d); }
  double SecondDerivative(double d) const override { return inner_.SecondDerivative(d); }
  double ActivationDistance() const override { return inner_.ActivationDistance(); }

 private:
  PiecewiseChi inner_{{16.0, 10.0}};
};

TEST(ChiFunction, BisectionInverseAgreesWithClosedForm) {
  const ScaledChi numeric;
  const PiecewiseChi closed({16.0, 10.0});
  for (double y : {1e-3, 1.0, 40.0, 79.9, 80.0, 80.1, 160.0, 1e6}) {
    EXPECT_NEAR(numeric.Inverse(y), closed.Inverse(y), 1e-12 * closed.Inverse(y)) << y;
  }
  EXPECT_THROW(numeric.Inverse(-1.0), std::invalid_argument);
}

TEST(PiecewiseChi, RefusesBadParametersNamingThem) {
  try {
    PiecewiseChi chi({16.0, -2.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "chi.d_star = -2: must be finite and > 0");
  }
  try {
    PiecewiseChi chi({std::nan(""), 10.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "chi.kappa_star = nan: must be finite and > 0");
  }
  EXPECT_THROW(PiecewiseChi({16.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
