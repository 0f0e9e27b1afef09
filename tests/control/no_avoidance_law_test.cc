// The "none" law (control/no_avoidance_law.h): the stick through the joystick prefilter, and
// nothing perception delivers changes it.
#include "control/no_avoidance_law.h"

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

TEST(NoAvoidanceLaw, IsThePrefilteredStickWhateverIsDelivered) {
  LawPlatform platform;
  platform.prefilter.bandwidth = 5.0;
  const std::unique_ptr<AvoidanceLaw> law = MakeNoAvoidanceLaw(platform, LawParameters());
  EXPECT_EQ(law->name(), "none");
  EXPECT_FALSE(law->needs().planes);
  EXPECT_FALSE(law->needs().returns);
  const ReferenceFilter prefilter(platform.prefilter);
  LawVehicleState vehicle;
  vehicle.p_I = Eigen::Vector3d(-0.5, 0.0, 0.0);  // 0.5 m before a wall
  PerceivedObstacles wall;
  wall.planes = {Plane{1, -Eigen::Vector3d::UnitX(), 0.0}};
  const Eigen::Vector3d stick(3.0, 0.0, 0.0);  // straight at it
  std::unique_ptr<AvoidanceLawState> state = law->Initial(vehicle);
  ReferenceFilterState expected;
  for (int tick = 0; tick < 1000; ++tick) {
    law->Deliver(*state, wall, vehicle);
    const LawOutput out = law->Evaluate(*state, stick, vehicle);
    ASSERT_EQ(out.reference.xdot, expected.v);
    ASSERT_EQ(out.reference.xddot, expected.a);
    ASSERT_EQ(out.reference.x3, expected.jerk);
    ASSERT_FALSE(out.intervening);
    ASSERT_EQ(out.planes, 0);
    law->Step(*state, stick, vehicle, out, 2e-3);
    expected = prefilter.Step(expected, stick, 2e-3);
  }
  // After 2 s = 10/w the prefilter has all but reached the stick (6.30/w for 95%).
  EXPECT_NEAR(law->Evaluate(*state, stick, vehicle).reference.xdot.x(), 3.0, 0.05);
}

}  // namespace
}  // namespace hoverguard
