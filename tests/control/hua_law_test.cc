// The "hua" law (control/hua_law.h) is exactly the composition it documents: speed clamp,
// braking envelope toward the delivered planes, prefilter, then MultiPlaneAvoidance, each
// computed here by hand from the parts and compared bit for bit over a flight of ticks.
#include "control/hua_law.h"

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

TEST(HuaLaw, IsTheClampTheEnvelopeThePrefilterAndTheSigmaSum) {
  HuaLawParams p;
  p.chi = {24.0, 2.5};
  p.max_safe_stick_speed = 2.5;
  p.braking.deceleration = 3.0;
  p.braking.latency = 0.3;
  p.braking.stop_distance = 0.5;
  LawPlatform platform;
  const HuaLaw law(p, platform);
  const MultiPlaneAvoidance avoidance(p.sigma, std::make_shared<PiecewiseChi>(p.chi),
                                      p.release_sigma, p.merge, p.bound);
  const ReferenceFilter prefilter(platform.prefilter);
  EXPECT_EQ(law.name(), "hua");
  EXPECT_TRUE(law.needs().planes);
  EXPECT_FALSE(law.needs().returns);

  LawVehicleState vehicle;
  vehicle.p_I = Eigen::Vector3d(-2.0, 0.0, -2.0);  // 2 m before the wall x = 0
  vehicle.xdot_I = Eigen::Vector3d(1.0, 0.0, 0.0);
  PerceivedObstacles obstacles;
  obstacles.planes = {Plane{3, -Eigen::Vector3d::UnitX(), 0.0}};
  const Eigen::Vector3d stick(4.0, 1.0, 0.0);  // faster than the safe speed, toward the wall

  std::unique_ptr<AvoidanceLawState> state = law.Initial(vehicle);
  law.Deliver(*state, obstacles, vehicle);
  MultiPlaneAvoidanceState expected_avoidance =
      avoidance.UpdatePlanes({}, obstacles.planes, vehicle.p_I);
  ReferenceFilterState expected_prefilter;
  for (int tick = 0; tick < 200; ++tick) {
    const LawOutput out = law.Evaluate(*state, stick, vehicle);
    const Eigen::Vector3d clamped = stick * (p.max_safe_stick_speed / stick.norm());
    const StickLimit limit = LimitStick(p.braking, clamped, obstacles.planes, vehicle.p_I);
    const MultiPlaneAvoidanceOutput avoid =
        avoidance.Evaluate(expected_avoidance, ReferenceFilter::Output(expected_prefilter),
                           vehicle.p_I, vehicle.xdot_I, vehicle.xddot_I);
    ASSERT_EQ(out.limited_I, limit.stick_I) << tick;
    ASSERT_EQ(out.reference.xdot, avoid.reference.xdot) << tick;
    ASSERT_EQ(out.reference.xddot, avoid.reference.xddot) << tick;
    ASSERT_EQ(out.reference.x3, avoid.reference.x3) << tick;
    ASSERT_EQ(out.correction_I, avoid.sigma_sum_I) << tick;
    ASSERT_EQ(out.sigma_max, avoid.sigma_max) << tick;
    ASSERT_EQ(out.sigma_max_plane, 3);
    ASSERT_EQ(out.planes, 1);
    ASSERT_EQ(out.intervening, avoid.sigma_sum_I.norm() > 0.05 || limit.limited) << tick;
    law.Step(*state, stick, vehicle, out, platform.dt_control);
    expected_avoidance = avoidance.Step(expected_avoidance, vehicle.p_I, vehicle.xdot_I,
                                        vehicle.xddot_I, platform.dt_control);
    expected_prefilter = prefilter.Step(expected_prefilter, limit.stick_I, platform.dt_control);
  }
  // The envelope held the approach speed toward the wall below v(2 m), and sigma pushes away.
  const LawOutput out = law.Evaluate(*state, stick, vehicle);
  EXPECT_TRUE(out.intervening);
  EXPECT_LE(Eta(out.limited_I, -Eigen::Vector3d::UnitX()),
            AllowedApproachSpeed(p.braking, 2.0) + 1e-12);
  EXPECT_LT(Eta(out.limited_I, -Eigen::Vector3d::UnitX()), 2.5 * 4.0 / stick.norm() - 0.1);  // limited
  EXPECT_GT(out.sigma_max, 0.0);
  EXPECT_LT(out.correction_I.x(), 0.0);  // along n = -e1, away from the wall
}

TEST(HuaLaw, AStateCloneContinuesTheSame) {
  HuaLawParams p;
  LawPlatform platform;
  const HuaLaw law(p, platform);
  LawVehicleState vehicle;
  PerceivedObstacles obstacles;
  obstacles.planes = {Plane{1, -Eigen::Vector3d::UnitX(), 1.5}};
  std::unique_ptr<AvoidanceLawState> a = law.Initial(vehicle);
  law.Deliver(*a, obstacles, vehicle);
  const Eigen::Vector3d stick(1.0, 0.0, 0.0);
  for (int i = 0; i < 10; ++i) law.Step(*a, stick, vehicle, law.Evaluate(*a, stick, vehicle), 2e-3);
  std::unique_ptr<AvoidanceLawState> b = a->Clone();
  for (int i = 0; i < 10; ++i) {
    law.Step(*a, stick, vehicle, law.Evaluate(*a, stick, vehicle), 2e-3);
    law.Step(*b, stick, vehicle, law.Evaluate(*b, stick, vehicle), 2e-3);
  }
  EXPECT_EQ(law.Evaluate(*a, stick, vehicle).reference.xdot,
            law.Evaluate(*b, stick, vehicle).reference.xdot);
}

}  // namespace
}  // namespace hoverguard
