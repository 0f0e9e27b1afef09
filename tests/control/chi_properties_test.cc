#include "control/chi_properties.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

// A chi defined by lambdas, to build functions that break one property each.
class LambdaChi final : public ChiFunction {
 public:
  LambdaChi(std::function<double(double)> value, std::function<double(double)> derivative,
            double d_star)
      : value_(std::move(value)), derivative_(std::move(derivative)), d_star_(d_star) {}
  double Value(double d) const override { return value_(d); }
  double Derivative(double d) const override { return derivative_(d); }
  double SecondDerivative(double) const override { return 0.0; }
  double ActivationDistance() const override { return d_star_; }

 private:
  std::function<double(double)> value_, derivative_;
  double d_star_;
};

TEST(ChiProperties, Equation18SatisfiesAllThree) {
  for (const PiecewiseChi::Params params :
       {PiecewiseChi::Params{16.0, 10.0}, PiecewiseChi::Params{2.0, 10.0},
        PiecewiseChi::Params{80.0, 1.0}}) {
    const ChiPropertyReport report = CheckChiProperties(PiecewiseChi(params));
    EXPECT_TRUE(report.AllHold()) << report.failures;
    EXPECT_TRUE(report.failures.empty());
  }
}

TEST(ChiProperties, LinearChiHasFiniteIntegralAndViolates14) {
  const LambdaChi linear([](double s) { return s < 10 ? 16 * (10 - s) : 0.0; },
                         [](double s) { return s < 10 ? -16.0 : 0.0; }, 10.0);
  const ChiPropertyReport report = CheckChiProperties(linear);
  EXPECT_TRUE(report.decreasing);
  EXPECT_TRUE(report.vanishes_beyond_d_star);
  EXPECT_FALSE(report.integral_diverges);
  EXPECT_NE(report.failures.find("(14)"), std::string::npos);
}

TEST(ChiProperties, InverseSquareRootSingularityIsIntegrableAndViolates14) {
  const LambdaChi root([](double s) { return s < 1 ? 1 / std::sqrt(s) - 1 : 0.0; },
                       [](double s) { return s < 1 ? -0.5 / (s * std::sqrt(s)) : 0.0; }, 1.0);
  EXPECT_FALSE(CheckChiProperties(root).integral_diverges);
}

TEST(ChiProperties, PlateauViolates12) {
  // Flat at 10 on (2, 4): chi' = 0 there.
  auto value = [](double s) {
    if (s >= 10) return 0.0;
    if (s > 4) return 10.0 * (10 - s) / 6;
    if (s > 2) return 10.0;
    return 10.0 + 20.0 / s - 10.0;
  };
  auto derivative = [](double s) {
    if (s >= 10) return 0.0;
    if (s > 4) return -10.0 / 6;
    if (s > 2) return 0.0;
    return -20.0 / (s * s);
  };
  const ChiPropertyReport report = CheckChiProperties(LambdaChi(value, derivative, 10.0));
  EXPECT_FALSE(report.decreasing);
  EXPECT_TRUE(report.vanishes_beyond_d_star);
  EXPECT_TRUE(report.integral_diverges);
  EXPECT_NE(report.failures.find("(12)"), std::string::npos);
}

TEST(ChiProperties, NonZeroTailViolates13) {
  const LambdaChi tail([](double s) { return 1.0 / s; }, [](double s) { return -1.0 / (s * s); },
                       10.0);
  const ChiPropertyReport report = CheckChiProperties(tail);
  EXPECT_FALSE(report.vanishes_beyond_d_star);
  EXPECT_TRUE(report.decreasing);
  EXPECT_NE(report.failures.find("(13)"), std::string::npos);
}

TEST(ChiProperties, WrongDerivativeIsReported) {
  const LambdaChi wrong([](double s) { return s < 1 ? (1 - s) / s : 0.0; },
                        [](double s) { return s < 1 ? -2.0 / (s * s) : 0.0; }, 1.0);
  const ChiPropertyReport report = CheckChiProperties(wrong);
  EXPECT_FALSE(report.derivative_consistent);
  EXPECT_FALSE(report.AllHold());
}

}  // namespace
}  // namespace hoverguard
