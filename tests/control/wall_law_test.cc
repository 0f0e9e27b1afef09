// The single-wall law of Section V (control/wall_law.h): sigma only while the wall is within
// the detection range, x_dot_r = x_dot_xi + sigma n0, and the prefiltered stick before a wall
// is delivered.
#include "control/wall_law.h"

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

WallLawParams Params() {
  WallLawParams p;
  p.chi = {16.0, 10.0};  // Section V's kappa* = 16, d* = 10
  p.detection_range = 10.0;
  return p;
}

LawVehicleState At(double d, double speed) {
  LawVehicleState v;
  v.p_I = Eigen::Vector3d(-d, 0.0, 0.0);
  v.xdot_I = Eigen::Vector3d(speed, 0.0, 0.0);
  return v;
}

TEST(WallLaw, SenseTheWallOnlyWithinTheDetectionRange) {
  const WallLaw law(Params(), LawPlatform{});
  PerceivedObstacles wall;
  wall.planes = {Plane{0, -Eigen::Vector3d::UnitX(), 0.0}};
  const Eigen::Vector3d stick(5.0, 0.0, 0.0);
  for (double d : {12.0, 10.5, 8.0}) {
    std::unique_ptr<AvoidanceLawState> state = law.Initial(At(d, 0.0));
    law.Deliver(*state, wall, At(d, 0.0));
    const auto& s = static_cast<const WallLawState&>(*state);
    EXPECT_EQ(law.Measure(s, At(d, 1.0)).detected, d < 10.0) << d;
    for (int tick = 0; tick < 500; ++tick) {
      law.Step(*state, stick, At(d, 1.0), law.Evaluate(*state, stick, At(d, 1.0)), 1e-3);
    }
    const LawOutput out = law.Evaluate(*state, stick, At(d, 1.0));
    const SigmaOutput sigma = law.Sigma(s, At(d, 1.0));
    if (d < 10.0) {
      EXPECT_GT(sigma.sigma, 0.1) << d;
    } else {
      EXPECT_EQ(sigma.sigma, 0.0) << d;
    }
    // x_dot_r = x_dot_xi + sigma n0 (eq. (10)).
    EXPECT_EQ(out.reference.xdot, (s.prefilter.v + sigma.sigma * -Eigen::Vector3d::UnitX()).eval());
    EXPECT_EQ(out.sigma_max, sigma.sigma);
  }
}

TEST(WallLaw, WithoutAWallIsThePrefilteredStick) {
  const WallLaw law(Params(), LawPlatform{});
  std::unique_ptr<AvoidanceLawState> state = law.Initial(At(5.0, 0.0));
  const Eigen::Vector3d stick(2.0, 0.0, 0.0);
  for (int tick = 0; tick < 100; ++tick) {
    law.Step(*state, stick, At(5.0, 0.0), law.Evaluate(*state, stick, At(5.0, 0.0)), 1e-3);
  }
  const LawOutput out = law.Evaluate(*state, stick, At(5.0, 0.0));
  EXPECT_EQ(out.reference.xdot, static_cast<const WallLawState&>(*state).prefilter.v);
  EXPECT_GT(out.reference.xdot.x(), 0.0);
  EXPECT_EQ(out.planes, 0);
}

TEST(WallLaw, RefusesABadDetectionRange) {
  WallLawParams p = Params();
  p.detection_range = -1.0;
  EXPECT_THROW(WallLaw(p, LawPlatform{}), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
