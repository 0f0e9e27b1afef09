#include "control/reference_bound.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

using Eigen::Vector3d;

// A raw reference along a smooth trajectory that rises through the knee to far beyond the bound
// and turns meanwhile: u(t) = (40 t^2, 6 sin 2t, -t^3).
VelocityReference Raw(double t) {
  VelocityReference r;
  r.xdot = Vector3d(40 * t * t, 6 * std::sin(2 * t), -t * t * t);
  r.xddot = Vector3d(80 * t, 12 * std::cos(2 * t), -3 * t * t);
  r.x3 = Vector3d(80, -24 * std::sin(2 * t), -6 * t);
  return r;
}

TEST(ReferenceBound, BelowTheKneeTheReferenceIsUnchangedBitForBit) {
  ReferenceBoundParams params;
  params.max_speed = 10;
  params.max_accel = 20;
  VelocityReference r;
  r.xdot = Vector3d(4, -3, 1);  // 5.1 < 7
  r.xddot = Vector3d(-8, 6, 0);  // 10 < 14
  r.x3 = Vector3d(100, 0, -50);
  const BoundedReference out = BoundReference(params, r);
  EXPECT_FALSE(out.speed_bounded);
  EXPECT_FALSE(out.accel_bounded);
  EXPECT_EQ(out.reference.xdot, r.xdot);
  EXPECT_EQ(out.reference.xddot, r.xddot);
  EXPECT_EQ(out.reference.x3, r.x3);
  // No bound (the default): the identity, whatever the size.
  r.xdot *= 1e6;
  EXPECT_EQ(BoundReference(ReferenceBoundParams{}, r).reference.xdot, r.xdot);
}

TEST(ReferenceBound, HugeReferencesStayWithinTheBound) {
  ReferenceBoundParams params;
  params.max_speed = 10;
  params.max_accel = 20;
  VelocityReference r;
  r.xdot = Vector3d(3850, 10, 0);
  r.xddot = Vector3d(-1e5, 3e4, 0);
  const BoundedReference out = BoundReference(params, r);
  EXPECT_TRUE(out.speed_bounded);
  EXPECT_TRUE(out.accel_bounded);
  EXPECT_LE(out.reference.xdot.norm(), 10.0 * (1 + 1e-15));
  EXPECT_GT(out.reference.xdot.norm(), 9.99);  // saturated, not cut to zero
  EXPECT_NEAR(out.reference.xdot.normalized().dot(r.xdot.normalized()), 1.0, 1e-15);  // same direction
  EXPECT_LE(out.reference.xddot.norm(), 20.0 * (1 + 1e-15));
  EXPECT_TRUE(out.reference.x3.allFinite());
}

TEST(ReferenceBound, DerivativesAreTheExactDerivativesAlongATrajectory) {
  ReferenceBoundParams params;
  params.max_speed = 12;
  params.max_accel = std::numeric_limits<double>::infinity();
  const double h = 1e-5;
  int active = 0;
  for (double t = 0.05; t < 1.5; t += 0.01) {  // |u| from 0.6 to 135 m/s: through the knee (8.4)
    const BoundedReference a = BoundReference(params, Raw(t - h));
    const BoundedReference b = BoundReference(params, Raw(t));
    const BoundedReference c = BoundReference(params, Raw(t + h));
    active += b.speed_bounded;
    const Vector3d fd1 = (c.reference.xdot - a.reference.xdot) / (2 * h);
    const Vector3d fd2 = (c.reference.xddot - a.reference.xddot) / (2 * h);
    EXPECT_LE((fd1 - b.reference.xddot).norm(), 1e-6 * (1 + b.reference.xddot.norm())) << "t = " << t;
    EXPECT_LE((fd2 - b.reference.x3).norm(), 1e-5 * (1 + b.reference.x3.norm())) << "t = " << t;
    EXPECT_LE(b.reference.xdot.norm(), 12.0 * (1 + 1e-15));
  }
  EXPECT_GT(active, 100);
  // With the acceleration bound active x_r^(3) is still the derivative of the bounded x_ddot_r.
  params.max_accel = 15;
  int accel_active = 0;
  for (double t = 0.05; t < 1.5; t += 0.01) {
    const BoundedReference a = BoundReference(params, Raw(t - h));
    const BoundedReference b = BoundReference(params, Raw(t));
    const BoundedReference c = BoundReference(params, Raw(t + h));
    accel_active += b.accel_bounded;
    const Vector3d fd2 = (c.reference.xddot - a.reference.xddot) / (2 * h);
    EXPECT_LE((fd2 - b.reference.x3).norm(), 1e-5 * (1 + b.reference.x3.norm())) << "t = " << t;
    EXPECT_LE(b.reference.xddot.norm(), 15.0 * (1 + 1e-15));
  }
  EXPECT_GT(accel_active, 10);
}

TEST(ReferenceBound, TheMapIsTwiceDifferentiableAtTheKnee) {
  // s(x) along a straight line through the knee: the slope is 1 and the curvature 0 on both sides.
  const double limit = 10, knee = 0.7, k = knee * limit, h = 1e-4;
  const auto s = [&](double x) {
    return SaturateRadially(limit, knee, Vector3d(x, 0, 0), Vector3d::Zero(), Vector3d::Zero()).y.x();
  };
  EXPECT_NEAR((s(k + h) - s(k - h)) / (2 * h), 1.0, 1e-8);
  EXPECT_NEAR((s(k + h) - 2 * s(k) + s(k - h)) / (h * h), 0.0, 1e-3);
  EXPECT_LE(s(1e6), limit);
  EXPECT_GT(s(1e6), limit - 1e-9);
}

TEST(ReferenceBound, RefusesBadParametersNamingThem) {
  const auto error = [](const ReferenceBoundParams& p) {
    try {
      p.Validate("avoidance.bound");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ReferenceBoundParams p;
  EXPECT_EQ(error(p), "no error");
  p.max_speed = 0;
  EXPECT_EQ(error(p), "avoidance.bound.max_speed = 0: must be finite and > 0");
  p = ReferenceBoundParams{};
  p.max_accel = -1;
  EXPECT_EQ(error(p), "avoidance.bound.max_accel = -1: must be finite and > 0");
  p = ReferenceBoundParams{};
  p.knee = 1;
  EXPECT_EQ(error(p), "avoidance.bound.knee = 1: must be in (0, 1)");
}

}  // namespace
}  // namespace hoverguard
