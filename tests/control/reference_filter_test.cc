// Tests of control/reference_filter.h: critically damped third-order prefilter w^3 / (s + w)^3,
// exact zero-order-hold discretisation.

#include "control/reference_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

using Eigen::Vector3d;

// Step response of w^3/(s+w)^3 to a unit step from rest, x = w t:
//   v = 1 - e^-x (1 + x + x^2/2),  a = w^3 t^2 e^-x / 2,  jerk = w^3 e^-x (t - w t^2 / 2).
double StepV(double w, double t) {
  const double x = w * t;
  return 1.0 - std::exp(-x) * (1.0 + x + 0.5 * x * x);
}
double StepA(double w, double t) { return 0.5 * w * w * w * t * t * std::exp(-w * t); }
double StepJerk(double w, double t) {
  return w * w * w * std::exp(-w * t) * (t - 0.5 * w * t * t);
}

ReferenceFilter Filter(double w) {
  ReferenceFilterParams p;
  p.bandwidth = w;
  return ReferenceFilter(p);
}

TEST(ReferenceFilter, DefaultBandwidthIsTen) {
  EXPECT_DOUBLE_EQ(ReferenceFilterParams{}.bandwidth, 10.0);
}

TEST(ReferenceFilter, StepResponseMatchesClosedFormAtEverySample) {
  const double w = 10.0, dt = 1e-3;
  const ReferenceFilter f = Filter(w);
  const Vector3d U(2.0, -1.0, 0.5);
  ReferenceFilterState s;
  double worst = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    s = f.Step(s, U, dt);
    const double t = k * dt;
    worst = std::max(worst, (s.v - U * StepV(w, t)).norm());
    worst = std::max(worst, (s.a - U * StepA(w, t)).norm() / w);
    worst = std::max(worst, (s.jerk - U * StepJerk(w, t)).norm() / (w * w));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(ReferenceFilter, StepReachesTargetWithZeroSteadyError) {
  const ReferenceFilter f = Filter(10.0);
  const Vector3d U(5.0, -3.0, 1.0);
  ReferenceFilterState s;
  for (int k = 0; k < 500; ++k) s = f.Step(s, U, 0.01);  // 5 s = 50 / w
  EXPECT_LE((s.v - U).norm(), 1e-12);
  EXPECT_LE(s.a.norm(), 1e-12);
  EXPECT_LE(s.jerk.norm(), 1e-11);
}

TEST(ReferenceFilter, StepPeakAccelerationIs2ExpMinus2WUAtTwoOverW) {
  for (double w : {5.0, 10.0, 20.0}) {
    const ReferenceFilter f = Filter(w);
    const double U = 3.0, dt = 1e-4;
    ReferenceFilterState s;
    double peak = 0.0, t_peak = 0.0;
    for (int k = 1; k * dt < 10.0 / w; ++k) {
      s = f.Step(s, Vector3d(U, 0.0, 0.0), dt);
      if (s.a.x() > peak) {
        peak = s.a.x();
        t_peak = k * dt;
      }
    }
    const double expected = 2.0 * std::exp(-2.0) * w * U;
    EXPECT_NEAR(peak, expected, 0.005 * expected) << "w = " << w;
    EXPECT_NEAR(t_peak, 2.0 / w, 1.5 * dt) << "w = " << w;
  }
  EXPECT_NEAR(2.0 * std::exp(-2.0), 0.271, 5e-4);  // the header's 0.271 w U
}

TEST(ReferenceFilter, NinetyFivePercentOfStepAtSixPointThreeOverW) {
  const double w = 10.0, dt = 1e-4;
  const ReferenceFilter f = Filter(w);
  ReferenceFilterState s;
  double t95 = -1.0;
  for (int k = 1; k < 20000; ++k) {
    s = f.Step(s, Vector3d(-4.0, 0.0, 0.0), dt);
    if (s.v.x() <= -0.95 * 4.0) {
      t95 = k * dt;
      break;
    }
  }
  EXPECT_NEAR(t95, 6.30 / w, 0.01 * 6.30 / w);
  // The response is monotone (no overshoot): critically damped.
  for (int k = 0; k < 5000; ++k) s = f.Step(s, Vector3d(-4.0, 0.0, 0.0), dt);
  EXPECT_GE(s.v.x(), -4.0 - 1e-12);
}

TEST(ReferenceFilter, SinusoidSteadyAmplitudeRatioIsCubedFirstOrderGain) {
  const double w = 10.0, dt = 1e-3;
  const ReferenceFilter f = Filter(w);
  for (double freq : {0.5, 1.0, 3.0}) {
    const double Omega = 2.0 * M_PI * freq;
    ReferenceFilterState s;
    double amplitude = 0.0;
    const int steps = static_cast<int>(std::lround((5.0 + 2.0 / freq) / dt));
    for (int k = 0; k < steps; ++k) {
      const double t = k * dt;
      // Hold the stick at the step's midpoint value (a ZOH of the sampled sinusoid).
      s = f.Step(s, Vector3d(std::sin(Omega * (t + 0.5 * dt)), 0.0, 0.0), dt);
      if (t > 5.0) amplitude = std::max(amplitude, std::abs(s.v.x()));
    }
    const double expected = std::pow(1.0 + (Omega / w) * (Omega / w), -1.5);
    EXPECT_NEAR(amplitude, expected, 0.01 * expected) << "f = " << freq;
  }
}

TEST(ReferenceFilter, DerivativesAreConsistentIntegrals) {
  // Stick piecewise constant over 10 ms holds (a sampled sinusoid plus jumps); inside each hold
  // the state is smooth, so composite Simpson on 1 ms sub-steps integrates a and jerk exactly
  // enough: int a dt = delta v and int jerk dt = delta a.
  const double w = 10.0, hold = 0.01, h = 0.001;
  const int sub = 10;
  const ReferenceFilter f = Filter(w);
  ReferenceFilterState s;
  s.v = Vector3d(1.0, -2.0, 0.0);
  const ReferenceFilterState s0 = s;
  Vector3d int_a = Vector3d::Zero(), int_jerk = Vector3d::Zero();
  for (int j = 0; j < 300; ++j) {
    const double t = j * hold;
    const Vector3d stick(3.0 * std::sin(2.0 * t), t < 1.5 ? 4.0 : -2.0, t < 0.7 ? 0.0 : 1.0);
    ReferenceFilterState x = s;
    Vector3d sum_a = x.a, sum_j = x.jerk;  // Simpson weights 1, 4, 2, ..., 4, 1
    for (int i = 1; i <= sub; ++i) {
      x = f.Step(x, stick, h);
      const double weight = (i == sub) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      sum_a += weight * x.a;
      sum_j += weight * x.jerk;
    }
    int_a += h / 3.0 * sum_a;
    int_jerk += h / 3.0 * sum_j;
    s = x;
  }
  EXPECT_LE((int_a - (s.v - s0.v)).norm(), 1e-6) << int_a.transpose();
  EXPECT_LE((int_jerk - (s.a - s0.a)).norm(), 1e-6) << int_jerk.transpose();
  EXPECT_GT((s.v - s0.v).norm(), 1.0);  // non-trivial motion
}

TEST(ReferenceFilter, OneStepEqualsTwoHalfSteps) {
  const ReferenceFilter f = Filter(10.0);
  ReferenceFilterState s;
  s.v = Vector3d(1.0, -2.0, 3.0);
  s.a = Vector3d(4.0, 0.5, -6.0);
  s.jerk = Vector3d(-30.0, 12.0, 7.0);
  const Vector3d stick(-1.0, 5.0, 0.25);
  for (double dt : {1e-3, 0.02, 0.3}) {
    const ReferenceFilterState one = f.Step(s, stick, dt);
    const ReferenceFilterState two = f.Step(f.Step(s, stick, 0.5 * dt), stick, 0.5 * dt);
    EXPECT_LE((one.v - two.v).norm(), 1e-12) << "dt " << dt;
    EXPECT_LE((one.a - two.a).norm(), 1e-12) << "dt " << dt;
    EXPECT_LE((one.jerk - two.jerk).norm(), 1e-11) << "dt " << dt;
  }
}

TEST(ReferenceFilter, LargeStepEqualsManySmallSteps) {
  const ReferenceFilter f = Filter(8.0);
  const Vector3d stick(2.0, 0.0, -1.0);
  const ReferenceFilterState big = f.Step(ReferenceFilterState{}, stick, 0.5);
  ReferenceFilterState small;
  for (int k = 0; k < 500; ++k) small = f.Step(small, stick, 1e-3);
  EXPECT_LE((big.v - small.v).norm(), 1e-12);
  EXPECT_LE((big.a - small.a).norm(), 1e-11);
  EXPECT_LE((big.jerk - small.jerk).norm(), 1e-10);
  EXPECT_NEAR(big.v.x(), 2.0 * StepV(8.0, 0.5), 1e-12);
}

TEST(ReferenceFilter, ZeroStepIsIdentityAndRestAtStickStaysAtRest) {
  const ReferenceFilter f = Filter(10.0);
  ReferenceFilterState s;
  s.v = Vector3d(1.0, 2.0, 3.0);
  s.a = Vector3d(-1.0, 0.0, 2.0);
  s.jerk = Vector3d(5.0, 5.0, -5.0);
  const ReferenceFilterState same = f.Step(s, Vector3d(9.0, 9.0, 9.0), 0.0);
  EXPECT_EQ(same.v, s.v);
  EXPECT_EQ(same.a, s.a);
  EXPECT_EQ(same.jerk, s.jerk);
  ReferenceFilterState rest;
  rest.v = Vector3d(4.0, -1.0, 0.5);
  const ReferenceFilterState after = f.Step(rest, rest.v, 1.0);
  EXPECT_LE((after.v - rest.v).norm(), 1e-15);
  EXPECT_LE(after.a.norm(), 1e-15);
  EXPECT_LE(after.jerk.norm(), 1e-15);
}

TEST(ReferenceFilter, AxesAreIndependent) {
  const ReferenceFilter f = Filter(10.0);
  const ReferenceFilterState s = f.Step(ReferenceFilterState{}, Vector3d(0.0, 7.0, 0.0), 0.2);
  EXPECT_EQ(s.v.x(), 0.0);
  EXPECT_EQ(s.v.z(), 0.0);
  EXPECT_EQ(s.a.x(), 0.0);
  EXPECT_EQ(s.jerk.z(), 0.0);
  EXPECT_NEAR(s.v.y(), 7.0 * StepV(10.0, 0.2), 1e-12);
  EXPECT_NEAR(s.a.y(), 7.0 * StepA(10.0, 0.2), 1e-11);
  EXPECT_NEAR(s.jerk.y(), 7.0 * StepJerk(10.0, 0.2), 1e-10);
}

TEST(ReferenceFilter, OutputMapsStateToVelocityReference) {
  ReferenceFilterState s;
  s.v = Vector3d(1.0, 2.0, 3.0);
  s.a = Vector3d(4.0, 5.0, 6.0);
  s.jerk = Vector3d(7.0, 8.0, 9.0);
  const VelocityReference r = ReferenceFilter::Output(s);
  EXPECT_EQ(r.xdot, s.v);
  EXPECT_EQ(r.xddot, s.a);
  EXPECT_EQ(r.x3, s.jerk);
}

TEST(ReferenceFilter, NonPositiveBandwidthIsRejectedWithFieldPath) {
  for (double bad : {0.0, -1.0}) {
    ReferenceFilterParams p;
    p.bandwidth = bad;
    try {
      ReferenceFilter f(p);
      ADD_FAILURE() << "accepted bandwidth " << bad;
    } catch (const std::invalid_argument& e) {
      const std::string expected = "reference_filter.bandwidth = " + std::string(bad == 0.0 ? "0" : "-1");
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace hoverguard
