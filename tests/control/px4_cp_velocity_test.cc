// The law px4_cp_velocity (PX4's legacy velocity-based Collision Prevention, <= v1.15) on the
// canonical scenes of law_scenes.h, with the 16 x 1800 scan's returns every 0.1 s, the kinematic
// vehicle, PX4's defaults and CP_DIST 2 m. Each test states what the law does, with the numbers
// measured; the known complaints (docs/LAWS.md) appear as facts.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "control/px4_cp_velocity_law.h"
#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {

using law_scenes::Constant;
using law_scenes::Flight;
using law_scenes::FlightOptions;
using law_scenes::Fly;

LawPlatform Platform() {
  LawPlatform p;
  p.sensing_range = 40.0;
  p.perception_period = 0.1;
  return p;
}

std::unique_ptr<AvoidanceLaw> Law(std::map<std::string, std::string> values = {}) {
  return MakePx4CpVelocityLaw(Platform(),
                              LawParameters("avoidance.px4_cp_velocity", std::move(values)));
}

Flight FlyScene(const law_scenes::Scene& scene, const Eigen::Vector3d& stick,
                double duration = 15.0, bool returns = true, double max_range = 40.0,
                std::map<std::string, std::string> values = {}) {
  FlightOptions o;
  o.returns = returns;
  o.max_range = max_range;
  o.duration = duration;
  return Fly(*Law(std::move(values)), Platform(), scene, Constant(stick), o);
}

// How often the limiting bin jumps between the bins near 0 deg and those near 90 deg.
int WallSwitches(const Flight& f) {
  int switches = 0, previous = -1;
  for (const LawOutput& o : f.outputs) {
    if (o.sigma_max_plane < 0) continue;
    const int wall = std::abs(std::remainder(o.sigma_max_plane * 5.0, 360.0)) < 45.0 ? 0 : 1;
    if (previous >= 0 && wall != previous) ++switches;
    previous = wall;
  }
  return switches;
}

TEST(Px4CpVelocityLaw, FactoryReadsItsParametersAndRefusesTheAccelerationLawsOnes) {
  const auto law = Law({{"cp_dist", "1"}, {"mpc_xy_p", "1.2"}});
  EXPECT_EQ(law->name(), "px4_cp_velocity");
  EXPECT_TRUE(law->needs().returns);
  const auto& p = dynamic_cast<const Px4CpVelocityLaw&>(*law).params();
  EXPECT_DOUBLE_EQ(p.cp_dist, 1.0);
  EXPECT_DOUBLE_EQ(p.mpc_xy_p, 1.2);
  EXPECT_DOUBLE_EQ(p.cp_guide_ang, 30.0);
  try {
    Law({{"mpc_xy_vel_p_acc", "1.8"}});  // only the acceleration-based law reads it
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "avoidance.px4_cp_velocity.mpc_xy_vel_p_acc = '1.8': not a parameter of this law");
  }
  EXPECT_THROW(Law({{"cp_delay", "-0.1"}}), std::invalid_argument);
}

TEST(Px4CpVelocityLaw, OutputIsThePrefilteredSetpointAndEvaluateKeepsTheState) {
  const auto law = Law();
  LawVehicleState vehicle;
  auto state = law->Initial(vehicle);
  PerceivedObstacles obstacles;
  obstacles.returns = law_scenes::NoData().Scan(vehicle.p_I, 0.5, 40.0);
  law->Deliver(*state, obstacles, vehicle);
  const Eigen::Vector3d stick(3.0, 0.0, -0.5);
  const ReferenceFilter filter(Platform().prefilter);
  ReferenceFilterState expected;
  for (int k = 0; k < 100; ++k) {
    const LawOutput out = law->Evaluate(*state, stick, vehicle);
    ASSERT_EQ(out.reference.xdot, expected.v);
    ASSERT_EQ(out.reference.xddot, expected.a);
    ASSERT_EQ(out.reference.x3, expected.jerk);
    EXPECT_EQ(out.limited_I, stick);  // free space: unchanged
    EXPECT_FALSE(out.intervening);
    law->Step(*state, stick, vehicle, out, 2e-3);
    expected = filter.Step(expected, stick, 2e-3);
    vehicle.t += 2e-3;
  }
  const auto copy = state->Clone();
  EXPECT_EQ(law->Evaluate(*state, stick, vehicle).reference.xdot,
            law->Evaluate(*copy, stick, vehicle).reference.xdot);
}

TEST(Px4CpVelocityLaw, WallHeadOnStopsAtTheKeepDistance) {
  for (double speed : {2.0, 5.0}) {
    const Flight f = FlyScene(law_scenes::WallHeadOn(), {speed, 0.0, 0.0});
    EXPECT_NEAR(f.min_distance, 2.0, 0.005) << speed;
    EXPECT_LT(f.v.back().norm(), 1e-3) << speed;
  }
  // At 5 m/s the limit min(MPC_XY_P s, Vmax(s)) holds the vehicle to 3.83 m/s at most.
  double vmax = 0.0;
  for (const Eigen::Vector3d& v : FlyScene(law_scenes::WallHeadOn(), {5.0, 0.0, 0.0}).v) {
    vmax = std::max(vmax, v.norm());
  }
  EXPECT_NEAR(vmax, 3.83, 0.03);
}

TEST(Px4CpVelocityLaw, WallAt45StopsWithoutSliding) {
  // #12561 removed sliding: the setpoint keeps its (guided) direction and only its speed is
  // limited. Guidance turns it 30 deg off the stick, and the vehicle stops 2.0 m from the wall,
  // at (16.9, -9.8), on the -30 deg line.
  const Flight f = FlyScene(law_scenes::WallAt45(), {5.0, 0.0, 0.0});
  EXPECT_NEAR(f.min_distance, 2.0, 0.01);
  EXPECT_LT(f.v.back().norm(), 0.03);
  EXPECT_NEAR(std::atan2(f.p_end.y(), f.p_end.x()) * 180.0 / M_PI, -30.0, 0.1);
  // Without guidance the stop is straight ahead, 2 sqrt 2 m short of the wall along x.
  const Flight g =
      FlyScene(law_scenes::WallAt45(), {5.0, 0.0, 0.0}, 15.0, true, 40.0, {{"cp_guide_ang", "0"}});
  EXPECT_NEAR(g.p_end.y(), 0.0, 1e-6);
  EXPECT_NEAR(g.p_end.x(), 10.0 - 2.0 * std::sqrt(2.0), 0.02);
}

TEST(Px4CpVelocityLaw, InsideCornerStopsAndTheLimitPingPongsBetweenTheWalls) {
  // Along the bisector the vehicle stops 2.0 m from both walls; the limiting bin alternates
  // between the two walls 172 times in 20 s (measured, at 5 m/s): the corner ping-pong of the
  // complaints (#23507, #22464), here in the constraint (the kinematic vehicle tracks it smoothly).
  const Flight f =
      FlyScene(law_scenes::InsideCorner(), Eigen::Vector3d(1.0, 1.0, 0.0).normalized() * 5.0, 20.0);
  EXPECT_NEAR(f.min_distance, 2.0, 0.005);
  EXPECT_NEAR(f.p_end.x(), 8.0, 0.01);
  EXPECT_NEAR(f.p_end.y(), 8.0, 0.01);
  EXPECT_GT(WallSwitches(f), 100);
  // 10 deg off the wall's normal it stops at the first wall and stays there (no sliding to the
  // corner): y = 8 tan(10 deg) = 1.41.
  const Eigen::Vector3d off(std::cos(10.0 * M_PI / 180.0), std::sin(10.0 * M_PI / 180.0), 0.0);
  const Flight g = FlyScene(law_scenes::InsideCorner(), off * 5.0, 20.0);
  EXPECT_NEAR(g.p_end.x(), 8.0, 0.01);
  EXPECT_NEAR(g.p_end.y(), 8.0 * std::tan(10.0 * M_PI / 180.0), 0.02);
}

TEST(Px4CpVelocityLaw, ThreeMetreCorridorBlocksMotion) {
  // Both walls within CP_DIST: every bin ahead with a positive projection has s = 0, so the limit
  // is 0 and the vehicle never leaves the start. With CP_DIST 1 m it flies the corridor's centre,
  // at 0.91 m/s for a 5 m/s stick (the bins 50-60 deg off the axis limit it).
  Flight f = FlyScene(law_scenes::Corridor3m(), {5.0, 0.0, 0.0});
  EXPECT_LT((f.p_end - Eigen::Vector3d(0.0, 0.0, -2.0)).norm(), 1e-9);
  f = FlyScene(law_scenes::Corridor3m(), {5.0, 0.0, 0.0}, 15.0, true, 40.0, {{"cp_dist", "1"}});
  EXPECT_NEAR(f.v.back().x(), 0.91, 0.01);
  EXPECT_NEAR(f.min_distance, 1.5, 1e-6);
}

TEST(Px4CpVelocityLaw, TwoTrunksStopItInFront) {
  // The gap is narrower than 2 CP_DIST: the vehicle stops 2.0 m from the trunks, at (7.8, -1.6).
  const Flight f = FlyScene(law_scenes::TwoTrunks(), {5.0, 0.0, 0.0});
  EXPECT_NEAR(f.min_distance, 2.0, 0.005);
  EXPECT_NEAR(f.p_end.x(), 7.80, 0.02);
  EXPECT_NEAR(f.p_end.y(), -1.58, 0.03);
  EXPECT_LT(f.v.back().norm(), 1e-3);
}

TEST(Px4CpVelocityLaw, NoDataBlocksMotionAndShortRangeCapsTheSpeed) {
  Flight f = FlyScene(law_scenes::NoData(), {5.0, 0.0, 0.0}, 8.0, false);
  EXPECT_EQ(f.p_end, Eigen::Vector3d(0.0, 0.0, -2.0));
  // Free space within a 40 m range: the stick passes.
  f = FlyScene(law_scenes::NoData(), {10.0, 0.0, 0.0});
  EXPECT_NEAR(f.v.back().x(), 10.0, 1e-3);
  // A 20 m range: free bins at 20 m limit the speed to v = Vmax(20 - 2 - 0.4 v) = 7.5 m/s exactly
  // (Vmax(15) = (-4.5 + sqrt(20.25 + 360)) / 2 = 7.5; MPC_XY_P s = 14.25 is larger).
  f = FlyScene(law_scenes::NoData(), {10.0, 0.0, 0.0}, 15.0, true, 20.0);
  EXPECT_NEAR(f.v.back().x(), 7.5, 0.01);
}

}  // namespace
}  // namespace hoverguard
