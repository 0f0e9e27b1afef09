// The law px4_cp (PX4 Collision Prevention, main) on the canonical scenes of law_scenes.h, with
// the 16 x 1800 scan's returns every 0.1 s, the kinematic vehicle, PX4's defaults and CP_DIST 2 m.
// Each test states what the law does, with the numbers measured; PX4's known complaints
// (docs/LAWS.md) appear as facts.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "control/px4_cp_law.h"
#include "control/px4_traj_math.h"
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
  return MakePx4CpLaw(Platform(), LawParameters("avoidance.px4_cp", std::move(values)));
}

Flight FlyScene(const law_scenes::Scene& scene, const Eigen::Vector3d& stick,
                double duration = 15.0, bool returns = true, double max_range = 40.0) {
  FlightOptions o;
  o.returns = returns;
  o.max_range = max_range;
  o.duration = duration;
  return Fly(*Law(), Platform(), scene, Constant(stick), o);
}

double MaxSpeed(const Flight& f) {
  double v = 0.0;
  for (const Eigen::Vector3d& x : f.v) v = std::max(v, x.head<2>().norm());
  return v;
}

// Distance flown in the last `seconds`.
double Progress(const Flight& f, double seconds) {
  const std::size_t back = static_cast<std::size_t>(std::lround(seconds / 2e-3));
  return (f.p.back() - f.p[f.p.size() - 1 - back]).head<2>().norm();
}

TEST(Px4CpLaw, FactoryReadsPx4ParametersAndRefusesOthers) {
  const auto law = Law({{"cp_dist", "3"}, {"cp_go_no_data", "true"}, {"mpc_jerk_max", "10"}});
  EXPECT_EQ(law->name(), "px4_cp");
  EXPECT_TRUE(law->needs().returns);
  EXPECT_FALSE(law->needs().planes);
  const auto& p = dynamic_cast<const Px4CpLaw&>(*law).params();
  EXPECT_DOUBLE_EQ(p.cp_dist, 3.0);
  EXPECT_TRUE(p.cp_go_no_data);
  EXPECT_DOUBLE_EQ(p.mpc_jerk_max, 10.0);
  EXPECT_DOUBLE_EQ(p.cp_delay, 0.4);  // PX4's defaults otherwise
  EXPECT_DOUBLE_EQ(p.mpc_xy_vel_p_acc, 1.8);
  try {
    Law({{"avoid_margin", "2"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "avoidance.px4_cp.avoid_margin = '2': not a parameter of this law");
  }
  try {
    Law({{"cp_dist", "-1"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "avoidance.px4_cp.cp_dist = -1: must be finite and > 0");
  }
  EXPECT_THROW(Law({{"cp_go_no_data", "1"}}), std::invalid_argument);
}

TEST(Px4CpLaw, EvaluateKeepsTheStateAndCloneCopiesIt) {
  const auto law = Law();
  LawVehicleState vehicle;
  vehicle.p_I = {0.0, 0.0, -2.0};
  auto state = law->Initial(vehicle);
  PerceivedObstacles obstacles;
  obstacles.returns = law_scenes::WallHeadOn().Scan(vehicle.p_I, 0.5, 40.0);
  law->Deliver(*state, obstacles, vehicle);
  const Eigen::Vector3d stick(5.0, 0.0, 0.5);
  for (int k = 0; k < 100; ++k) {
    const LawOutput out = law->Evaluate(*state, stick, vehicle);
    law->Step(*state, stick, vehicle, out, 2e-3);
    vehicle.t += 2e-3;
  }
  const auto copy = state->Clone();
  const LawOutput a = law->Evaluate(*state, stick, vehicle);
  const LawOutput b = law->Evaluate(*state, stick, vehicle);
  const LawOutput c = law->Evaluate(*copy, stick, vehicle);
  EXPECT_EQ(a.reference.xdot, b.reference.xdot);
  EXPECT_EQ(a.reference.xdot, c.reference.xdot);
  EXPECT_EQ(a.reference.x3, c.reference.x3);
  EXPECT_GT(a.reference.xdot.x(), 0.0);
  EXPECT_GT(a.reference.xdot.z(), 0.0);  // the vertical stick through the prefilter
}

TEST(Px4CpLaw, YawDoesNotChangeWhatTheLawDoesInTheWorld) {
  // Bins are body-relative (the yaw at delivery) and read with the yaw at the tick: a vehicle
  // yawed 90 deg or 200 deg gets the same world reference as one facing north, when the yaw holds.
  const auto law = Law();
  auto run = [&](double yaw) {
    LawVehicleState vehicle;
    vehicle.p_I = {6.0, 0.0, -2.0};
    vehicle.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    auto state = law->Initial(vehicle);
    PerceivedObstacles o;
    o.returns = law_scenes::InsideCorner().Scan(vehicle.p_I, 0.5, 40.0);
    law->Deliver(*state, o, vehicle);
    dynamic_cast<Px4CpLawState&>(*state).xy.velocity = {3.0, 1.5};  // flying at the walls
    const Eigen::Vector3d stick(8.0, 4.0, 0.0);
    LawOutput out;
    for (int k = 0; k < 50; ++k) {  // 0.1 s, braking toward the wall 4 m ahead
      vehicle.t = k * 2e-3;
      out = law->Evaluate(*state, stick, vehicle);
      law->Step(*state, stick, vehicle, out, 2e-3);
    }
    return out;
  };
  const LawOutput north = run(0.0);
  EXPECT_TRUE(north.intervening);
  ASSERT_GE(north.sigma_max_plane, 0);
  for (double yaw : {M_PI / 2.0, 200.0 * M_PI / 180.0}) {
    const LawOutput yawed = run(yaw);
    EXPECT_NEAR((yawed.reference.xdot - north.reference.xdot).norm(), 0.0, 1e-9) << yaw;
    EXPECT_EQ(
        yawed.sigma_max_plane,
        Px4WrapBin(north.sigma_max_plane - static_cast<int>(std::lround(yaw * 180.0 / M_PI / 5.0))))
        << yaw;
  }
}

TEST(Px4CpLaw, ReferenceDerivativesAreConsistentAndJerkLimited) {
  const Flight f = FlyScene(law_scenes::WallHeadOn(), {10.0, 0.0, 0.0}, 6.0);
  const double dt = 2e-3;
  double max_jerk = 0.0;
  for (std::size_t k = 1; k < f.outputs.size(); ++k) {
    const VelocityReference& r = f.outputs[k].reference;
    const VelocityReference& q = f.outputs[k - 1].reference;
    // x_dot_r(k) = x_dot_r(k-1) + x_ddot_r(k) dt and x_r^(3)(k) = (x_ddot_r(k) - x_ddot_r(k-1)) /
    // dt.
    ASSERT_NEAR((r.xdot - q.xdot - r.xddot * dt).head<2>().norm(), 0.0, 1e-12) << k;
    ASSERT_NEAR((r.x3 - (r.xddot - q.xddot) / dt).head<2>().norm(), 0.0, 1e-8) << k;
    max_jerk = std::max(max_jerk, r.x3.norm());
  }
  EXPECT_LE(max_jerk, 8.0 + 1e-6);  // MPC_JERK_MAX (the tilt limit never cuts here)
  EXPECT_GT(max_jerk, 7.9);
}

TEST(Px4CpLaw, FreeSpaceWithinRangeLeavesTheStickAlone) {
  const Flight f = FlyScene(law_scenes::NoData(), {10.0, 0.0, 0.0});
  EXPECT_NEAR(f.v.back().x(), 10.0, 0.01);
  for (const LawOutput& o : f.outputs) {
    ASSERT_FALSE(o.intervening);
    ASSERT_LT(o.correction_I.norm(), 1e-12);
    ASSERT_EQ(o.planes, 0);
  }
}

TEST(Px4CpLaw, ShortRangeCapsTheSpeedWithNoObstacle) {
  // PR #11866's complaint, still true: with a 20 m lidar every free bin sits at 20 m and brakes.
  // Equilibrium of StickAccelerationXY with the constraint of the bin ahead (age 0 at max range):
  //   6 - 0.6 v + 1.8 (Vmax(20 - 2 - 0.4 v) - v) = 0.
  auto residual = [](double v) {
    return 6.0 - 0.6 * v + 1.8 * (Px4MaxSpeedFromDistance(8.0, 3.0, 18.0 - 0.4 * v) - v);
  };
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 60; ++i) (residual(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(lo, 8.07, 0.01);
  const Flight f = FlyScene(law_scenes::NoData(), {10.0, 0.0, 0.0}, 15.0, true, 20.0);
  EXPECT_NEAR(f.v.back().x(), lo, 0.01);
  EXPECT_TRUE(f.outputs.back().intervening);
}

TEST(Px4CpLaw, WallHeadOnStopsAtTheKeepDistanceFastButCreepsWhenSlow) {
  // Full stick (10 m/s): braking brings it to rest 2.00 m from the wall (CP_DIST).
  Flight f = FlyScene(law_scenes::WallHeadOn(), {10.0, 0.0, 0.0});
  EXPECT_NEAR(f.min_distance, 2.0, 0.02);
  EXPECT_LT(f.v.back().norm(), 0.01);
  EXPECT_NEAR(MaxSpeed(f), 2.59,
              0.03);  // the stick term is scaled by S(10 m) = 0.58 from the start
  // 5 m/s: S(d) falls to 0 quadratically at keep: after 15 s it is still 2.58 m away, creeping.
  f = FlyScene(law_scenes::WallHeadOn(), {5.0, 0.0, 0.0});
  EXPECT_NEAR(f.min_distance, 2.58, 0.03);
  EXPECT_GT(f.v.back().x(), 0.01);
  // 2 m/s: the vehicle never exceeds 0.77 m/s (the wall is within D = 10.5 m from the start).
  f = FlyScene(law_scenes::WallHeadOn(), {2.0, 0.0, 0.0});
  EXPECT_NEAR(MaxSpeed(f), 0.77, 0.02);
  EXPECT_NEAR(f.min_distance, 4.18, 0.05);
}

TEST(Px4CpLaw, WallAt45SlidesAlongItFarFromIt) {
  // Guidance turns the stick up to 30 deg toward free space and the tangential part is not
  // scaled: the vehicle slides along the wall (tangent (1, -1) / sqrt 2), 5.6 m off it.
  const Flight f = FlyScene(law_scenes::WallAt45(), {5.0, 0.0, 0.0});
  const Eigen::Vector2d tangent = Eigen::Vector2d(1.0, -1.0).normalized();
  EXPECT_GT(f.p_end.head<2>().dot(tangent), 55.0);
  EXPECT_NEAR(f.min_distance, 5.65, 0.05);
  EXPECT_NEAR(f.v.back().head<2>().dot(tangent), 4.67, 0.05);
}

TEST(Px4CpLaw, InsideCornerIsStuckCreepingShortOfTheKeepDistance) {
  // Into the corner along the bisector at 5 m/s: the scaled stick term fades out while the
  // constraint holds the vehicle; after 20 s it is 2.93 m from both walls and has moved less than
  // 0.3 m in the last 5 s. In this ideal flight the constraint never ping-pongs between the walls.
  const Flight f =
      FlyScene(law_scenes::InsideCorner(), Eigen::Vector3d(1.0, 1.0, 0.0).normalized() * 5.0, 20.0);
  EXPECT_NEAR(f.min_distance, 2.93, 0.03);
  EXPECT_LT(Progress(f, 5.0), 0.3);
  EXPECT_NEAR(f.p_end.x(), f.p_end.y(), 1e-6);
}

TEST(Px4CpLaw, CorridorSlowsToOneThirdOfTheStick) {
  // Both walls 1.5 m away, inside CP_DIST: the bins ahead-left and ahead-right brake (s < 0,
  // c = -P vp) and the vehicle flies the corridor's centre at 1.66 m/s for a 5 m/s stick.
  const Flight f = FlyScene(law_scenes::Corridor3m(), {5.0, 0.0, 0.0});
  EXPECT_NEAR(f.v.back().x(), 1.66, 0.03);
  EXPECT_NEAR(f.min_distance, 1.5, 1e-3);
  EXPECT_LT(std::abs(f.p_end.y()), 1e-3);
}

TEST(Px4CpLaw, TwoTrunksAreFlownAroundNotThrough) {
  // The 1.2 m gap is narrower than 2 CP_DIST: guidance steers the stick to the side, and the
  // vehicle passes the pair on the east side, never nearer than 4.8 m.
  const Flight f = FlyScene(law_scenes::TwoTrunks(), {5.0, 0.0, 0.0});
  EXPECT_GT(f.p_end.x(), 40.0);
  EXPECT_LT(f.p_end.y(), -8.0);
  EXPECT_NEAR(f.min_distance, 4.81, 0.05);
}

TEST(Px4CpLaw, NoDataBlocksMotionAndHoldsAfterFiveSeconds) {
  // #12741's complaint: without returns the stick does nothing.
  const Flight f = FlyScene(law_scenes::NoData(), {5.0, 0.0, 0.0}, 8.0, false);
  EXPECT_EQ(f.p_end, Eigen::Vector3d(0.0, 0.0, -2.0));
  EXPECT_TRUE(f.outputs.back().intervening);
  // Scans until t = 1.9 s, then none: from 2.4 s (0.5 s old) the stick is dropped and the drag
  // brakes; the no-data check runs at 2.4 s and then each time more than 1 s has passed (3.402,
  // 4.404, ...), so the hold (newest scan > 5 s old) latches at 7.41 s, and the stick stays ignored
  // when data returns at 8 s.
  // (The lidar's position is not moved here: the scene is empty.)
  const auto law = Law();
  LawVehicleState vehicle;
  auto state = law->Initial(vehicle);
  const Eigen::Vector3d stick(5.0, 0.0, 0.0);
  double v_at_2_5 = 0.0, t_hold = -1.0;
  for (int k = 0; k <= 5000; ++k) {  // 10 s
    vehicle.t = k * 2e-3;
    if (k % 50 == 0 && (vehicle.t < 2.0 || vehicle.t > 8.0)) {
      PerceivedObstacles o;
      o.time = vehicle.t;
      o.returns = law_scenes::NoData().Scan(vehicle.p_I, 0.5, 40.0);
      law->Deliver(*state, o, vehicle);
    }
    const LawOutput out = law->Evaluate(*state, stick, vehicle);
    if (k == 1250) v_at_2_5 = out.reference.xdot.x();
    if (vehicle.t >= 3.0 && vehicle.t < 6.9) {  // after the jerk-limited turn-around: drag only
      ASSERT_NEAR(out.reference.xddot.x(), -0.6 * out.reference.xdot.x(), 0.02) << vehicle.t;
    }
    law->Step(*state, stick, vehicle, out, 2e-3);
    if (t_hold < 0.0 && dynamic_cast<const Px4CpLawState&>(*state).hold) t_hold = vehicle.t;
  }
  EXPECT_NEAR(t_hold, 7.41, 0.005);
  EXPECT_GT(v_at_2_5, 1.5);
  EXPECT_EQ(law->Evaluate(*state, stick, vehicle).reference.xdot.x(), 0.0);  // held at rest
}

}  // namespace
}  // namespace hoverguard
