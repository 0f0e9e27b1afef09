#pragma once
// Potential functions chi(d) of Section III: non-increasing, smooth on (0, d*), and satisfying
//   (12) chi'(d) < 0 on (0, d*),  (13) chi(d) = 0 for d >= d*,  (14) int_0^{d*} chi = +inf.
// CheckChiProperties() (chi_properties.h) verifies (12)-(14) on a grid.

#include <string>

namespace hoverguard {

class ChiFunction {
 public:
  virtual ~ChiFunction() = default;

  // chi(d) for d > 0; +inf for d <= 0 (the limit at the obstacle).
  virtual double Value(double d) const = 0;
  // d chi / d d and d^2 chi / d d^2, for d > 0.
  virtual double Derivative(double d) const = 0;
  virtual double SecondDerivative(double d) const = 0;
  // d*: chi vanishes from here on, eq. (13).
  virtual double ActivationDistance() const = 0;

  // chi^{-1}(y) for y > 0: the d in (0, d*) with chi(d) = y; this is the equilibrium distance
  // d_e of Theorem 1 (y = eta) and Lemma 1 (y = kappa eta). The default bisects, relying on (12).
  virtual double Inverse(double y) const;
};

// Eq. (18): chi(s) = kappa* d*^2 / (4 s)  for 0 < s <= d*/2,
//                    kappa* (d* - s)       for d*/2 < s <= d*,
//                    0                     for s > d*.
// Continuous and C^1 at d*/2 (both branches give kappa* d*/2 and slope -kappa*); the slope
// jumps from -kappa* to 0 at d* (the paper's own choice).
class PiecewiseChi final : public ChiFunction {
 public:
  struct Params {
    double kappa_star = 16.0;  // [1/s] > 0, slope of the linear branch (Simulation 1: 16)
    double d_star = 10.0;      // [m] > 0, activation distance (Simulation 1: 10)
    // Throws std::invalid_argument naming "<path>.kappa_star" or "<path>.d_star" and the value.
    void Validate(const std::string& path) const;
  };

  explicit PiecewiseChi(const Params& params);  // validates with path "chi"

  double Value(double d) const override;
  double Derivative(double d) const override;
  double SecondDerivative(double d) const override;
  double ActivationDistance() const override { return params_.d_star; }
  double Inverse(double y) const override;  // closed form

  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace hoverguard
