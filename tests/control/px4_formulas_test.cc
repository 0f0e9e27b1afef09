// PX4 Collision Prevention's pieces against hand-computed values: TrajMath's Vmax, the stick
// scale S(d), the 72-bin map from known scans (bins, projection, band, yaw, ageing), the guidance
// cost, the braking constraint c n, the stick term, the no-data rules, StickAccelerationXY's
// integration and the legacy velocity limit.
#include <gtest/gtest.h>

#include <cmath>

#include "control/px4_collision_prevention.h"
#include "control/px4_collision_prevention_velocity.h"
#include "control/px4_obstacle_map.h"
#include "control/px4_params.h"
#include "control/px4_stick_acceleration.h"
#include "control/px4_traj_math.h"
#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A map: every bin free at 40 m, measured at t = 0 with min range 0.5 m, except `bins`.
Px4ObstacleMap FreeMap(std::initializer_list<std::pair<int, double>> bins = {}) {
  Px4ObstacleMap map;
  for (int i = 0; i < kPx4BinCount; ++i) {
    map.distance[i] = 40.0;
    map.timestamp[i] = 0.0;
    map.max_range[i] = 40.0;
    map.fov[i] = true;
  }
  for (const auto& [bin, d] : bins) map.distance[bin] = d;
  map.newest = 0.0;
  map.min_distance = 0.5;
  return map;
}

TEST(Px4TrajMath, MaxSpeedFromDistanceMatchesHandValuesAndItsEquation) {
  // j = 8, a = 3: b = 4 * 9 / 8 = 4.5; s = 10: v = (-4.5 + sqrt(20.25 + 240)) / 2.
  EXPECT_NEAR(Px4MaxSpeedFromDistance(8.0, 3.0, 10.0), 0.5 * (-4.5 + std::sqrt(260.25)), 1e-12);
  EXPECT_NEAR(Px4MaxSpeedFromDistance(8.0, 3.0, 10.0), 5.816133, 1e-6);
  EXPECT_DOUBLE_EQ(Px4MaxSpeedFromDistance(8.0, 3.0, 0.0), 0.0);
  // The braking equation it solves: v^2 = 2 a (s - 2 v a / j), for several s.
  for (double s : {0.3, 2.8, 15.0, 38.0}) {
    const double v = Px4MaxSpeedFromDistance(8.0, 3.0, s);
    EXPECT_NEAR(v * v, 2.0 * 3.0 * (s - 2.0 * v * 3.0 / 8.0), 1e-9) << s;
  }
  // A final speed: v^2 = v_f^2 + 2 a (s - 2 v a / j).
  const double v = Px4MaxSpeedFromDistance(8.0, 3.0, 5.0, 2.0);
  EXPECT_NEAR(v * v, 4.0 + 6.0 * (5.0 - 0.75 * v), 1e-9);
}

TEST(Px4CollisionPrevention, StickScaleIsQuadraticAboveKeepAndLinearBelow) {
  const Px4Params p;  // D = max(2, 10 / 0.95) = 10.526 m
  const double D = 10.0 / 0.95;
  EXPECT_DOUBLE_EQ(Px4StickScale(p, 2.0, 40.0), 1.0);
  EXPECT_NEAR(Px4StickScale(p, 2.0, 7.0), (5.0 / D) * (5.0 / D), 1e-12);
  EXPECT_NEAR(Px4StickScale(p, 2.0, 7.0), 0.225625, 1e-12);
  EXPECT_DOUBLE_EQ(Px4StickScale(p, 2.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(Px4StickScale(p, 2.0, 1.5), -0.5);  // metres, not divided by D: pushes back
  EXPECT_DOUBLE_EQ(Px4StickScale(p, 2.0, Px4ObstacleMap::kEmpty), 1.0);
  // A keep distance beyond MPC_VEL_MANUAL / MPC_XY_P becomes D.
  EXPECT_NEAR(Px4StickScale(p, 12.0, 18.0), (6.0 / 12.0) * (6.0 / 12.0), 1e-12);
}

TEST(Px4ObstacleMap, BinsOfAWallScanAreTheNearestHorizontalDistancePerFiveDegrees) {
  const law_scenes::Scene wall = law_scenes::WallHeadOn();  // x = 10
  const Eigen::Vector3d o(0.0, 0.0, -2.0);
  Px4ObstacleMap map;
  AddPx4Returns(wall.Scan(o, 0.5, 40.0), 1.0, 0.0, 1.0, &map);
  EXPECT_NEAR(map.distance[0], 10.0, 1e-5);  // the column at azimuth 0
  // Bin 9 (45 deg) starts at the first column rounding to it, 42.6 deg (columns every 0.2 deg).
  EXPECT_NEAR(map.distance[9], 10.0 / std::cos(42.6 * kDeg), 1e-4);
  // Bin 17 (85 deg): columns 82.6 .. 87.4 deg reach the wall at 10 / cos(82.6 deg) = 77.6 m, beyond
  // range: free to max range, as every bin facing away.
  EXPECT_DOUBLE_EQ(map.distance[17], 40.0);
  for (int i = 18; i <= 54; ++i) EXPECT_DOUBLE_EQ(map.distance[i], 40.0) << i;
  // Bin 14 (70 deg): columns from 67.6 deg: 26.2 m.
  EXPECT_NEAR(map.distance[14], 10.0 / std::cos(67.6 * kDeg), 1e-3);
  EXPECT_NEAR(map.distance[71], map.distance[1], 1e-5);  // symmetric
  for (int i = 0; i < kPx4BinCount; ++i) {
    EXPECT_DOUBLE_EQ(map.timestamp[i], 1.0);
    EXPECT_DOUBLE_EQ(map.max_range[i], 40.0);
    EXPECT_TRUE(map.fov[i]);
  }
  EXPECT_DOUBLE_EQ(map.min_distance, 0.5);
  EXPECT_DOUBLE_EQ(map.newest, 1.0);
}

TEST(Px4ObstacleMap, BodyFrameBinsTurnWithTheYawAtDelivery) {
  // Yawed 90 deg (nose east), the wall to the north is 90 deg counter-clockwise: bin 270 / 5 = 54.
  Px4ObstacleMap map;
  AddPx4Returns(law_scenes::WallHeadOn().Scan({0.0, 0.0, -2.0}, 0.5, 40.0), 0.0, M_PI / 2.0, 1.0,
                &map);
  EXPECT_NEAR(map.distance[54], 10.0, 1e-5);
  EXPECT_DOUBLE_EQ(map.distance[0], 40.0);
  // Read with the same yaw, bin 54 points north again.
  const Eigen::Vector2d n = Px4BinDirection(54, M_PI / 2.0);
  EXPECT_NEAR(n.x(), 1.0, 1e-12);
  EXPECT_NEAR(n.y(), 0.0, 1e-12);
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(Px4Yaw(q), 0.3, 1e-12);
}

TEST(Px4ObstacleMap, TheBandKeepsReturnsNearTheSensorsHeightAndProjectsThem) {
  RangeReturns r;
  r.valid = true;
  r.min_range = 0.5;
  r.max_range = 30.0;
  r.points_L = {{5.0f, 0.0f, -1.5f},   // 1.5 m above: out of the 1 m band
                {7.0f, 0.0f, 0.5f},    // in: bin 0 at 7 m
                {8.0f, 0.1f, 0.0f},    // bin 0 too, farther
                {3.0f, 4.0f, 0.9f},    // 53.13 deg -> bin round(10.63) = 11, horizontal 5 m
                {0.0f, -3.0f, 0.0f}};  // 270 deg -> bin 54
  Px4ObstacleMap map;
  AddPx4Returns(r, 2.0, 0.0, 1.0, &map);
  EXPECT_NEAR(map.distance[0], 7.0, 1e-6);
  EXPECT_NEAR(map.distance[11], 5.0, 1e-6);
  EXPECT_NEAR(map.distance[54], 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(map.distance[10], 30.0);
  EXPECT_DOUBLE_EQ(map.distance[12], 30.0);
  // Non-finite points are skipped.
  r.points_L.push_back({std::nanf(""), 1.0f, 0.0f});
  r.points_L.push_back({1.0f, 0.0f, std::nanf("")});
  AddPx4Returns(r, 2.0, 0.0, 1.0, &map);
  EXPECT_NEAR(map.distance[0], 7.0, 1e-6);
  // Ranges that make no sensor are refused.
  RangeReturns bad = r;
  bad.max_range = 0.4;
  try {
    AddPx4Returns(bad, 2.0, 0.0, 1.0, &map);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(
        e.what(),
        "returns: min_range = 0.5, max_range = 0.4: need 0 <= min_range < max_range < inf");
  }
  // A wider band takes the point above too.
  AddPx4Returns(r, 2.1, 0.0, 2.0, &map);
  EXPECT_NEAR(map.distance[0], 5.0, 1e-6);
}

TEST(Px4ObstacleMap, BinsOlderThanHalfASecondAreEmptyAndThenThereIsNoData) {
  const Px4ObstacleMap map = FreeMap({{0, 6.0}});
  Px4MapView v = ViewPx4Map(map, 0.4999);
  EXPECT_TRUE(v.data_present);
  EXPECT_EQ(v.closest_bin, 0);
  EXPECT_DOUBLE_EQ(v.closest_distance, 6.0);
  // At exactly 0.5 s PX4 keeps the bin (stale is > 0.5 s) but no longer counts it as data (< 0.5
  // s).
  v = ViewPx4Map(map, 0.5);
  EXPECT_FALSE(v.data_present);
  EXPECT_DOUBLE_EQ(v.distance[0], 6.0);
  v = ViewPx4Map(map, 0.5001);
  EXPECT_FALSE(v.data_present);
  EXPECT_EQ(v.distance[0], Px4ObstacleMap::kEmpty);
  EXPECT_EQ(v.closest_bin, -1);
  EXPECT_FALSE(ViewPx4Map(Px4ObstacleMap(), 0.0).data_present);  // never filled
}

TEST(Px4ObstacleMap, SetpointIndexFloorsWhileBinsRound) {
  const Eigen::Vector2d at3(std::cos(3.0 * kDeg), std::sin(3.0 * kDeg));
  EXPECT_EQ(Px4SetpointIndex(at3, 0.0), 0);   // floor(0.6)
  EXPECT_EQ(Px4BinAtDirection(at3, 0.0), 1);  // round(0.6)
  const Eigen::Vector2d at_minus3(std::cos(-3.0 * kDeg), std::sin(-3.0 * kDeg));
  EXPECT_EQ(Px4SetpointIndex(at_minus3, 0.0), 71);  // 357 deg
  EXPECT_EQ(Px4BinAtDirection(at_minus3, 0.0), 71);
  EXPECT_EQ(Px4BinAtDirection(Eigen::Vector2d(1.0, -1e-9), 0.0), 0);
}

TEST(Px4ObstacleMap, GuidanceTakesTheCheapestBinWithinTheGuidanceAngle) {
  // An obstacle at 5 m over bins -3..3, free (40 m) elsewhere; stick at 0 deg (bin 0), CP_DIST 2:
  // cost(i) = |i| - mean(d[i-1..i+1]) - d[i]: i = +-5: 5 - 40 - 40 = -75 (best, -5 found first),
  // i = +-6: -74, i = +-4: 4 - 28.33 - 40 = -64.3, i = 0: -10.
  Px4ObstacleMap map =
      FreeMap({{69, 5.0}, {70, 5.0}, {71, 5.0}, {0, 5.0}, {1, 5.0}, {2, 5.0}, {3, 5.0}});
  const Px4MapView v = ViewPx4Map(map, 0.0);
  EXPECT_EQ(Px4GuidedIndex(v, 0, 2.0, 30.0), 67);
  // A guidance angle of 20 deg (4 bins) reaches only i = -4 (4 - 28.33 - 40).
  EXPECT_EQ(Px4GuidedIndex(v, 0, 2.0, 20.0), 68);
  EXPECT_EQ(Px4GuidedIndex(v, 0, 2.0, 0.0), 0);
  // Free space everywhere: the stick's own bin.
  EXPECT_EQ(Px4GuidedIndex(ViewPx4Map(FreeMap(), 0.0), 30, 2.0, 30.0), 30);
  // Empty bins are never chosen and count CP_DIST in the mean: only bin 10 has data.
  Px4ObstacleMap sparse;
  sparse.distance[10] = 3.0;
  sparse.timestamp.fill(0.0);
  sparse.newest = 0.0;
  EXPECT_EQ(Px4GuidedIndex(ViewPx4Map(sparse, 0.0), 6, 2.0, 30.0), 10);
}

TEST(Px4CollisionPrevention, BrakingConstraintFollowsTheStopDistance) {
  const Px4Params p;
  const Px4ObstacleMap map = FreeMap({{0, 6.0}});
  const Eigen::Vector2d a_stick(6.0, 0.0), v(3.0, 0.0);
  // Age 0: s = 6 - 2 - 3 * 0.4 = 2.8, c = 1.8 (Vmax(2.8) - 3).
  Px4CpResult r = Px4ModifyAccelerationSetpoint(p, map, 0.0, 0.0, a_stick, v);
  ASSERT_TRUE(r.data_present);
  EXPECT_EQ(r.constraint_bin, 0);
  const double c0 = 1.8 * (0.5 * (-4.5 + std::sqrt(20.25 + 24.0 * 2.8)) - 3.0);
  EXPECT_NEAR(r.constraint, c0, 1e-12);
  EXPECT_NEAR(r.constraint, -1.033677, 1e-6);
  // The age counts for bins below max range: at t = 0.2, s = 6 - 2 - 3 * 0.6 = 2.2.
  r = Px4ModifyAccelerationSetpoint(p, map, 0.2, 0.0, a_stick, v);
  EXPECT_NEAR(r.constraint, 1.8 * (0.5 * (-4.5 + std::sqrt(20.25 + 24.0 * 2.2)) - 3.0), 1e-12);
  // Inside the stop distance: c = -P vp.
  r = Px4ModifyAccelerationSetpoint(p, FreeMap({{0, 2.5}}), 0.0, 0.0, a_stick, v);
  EXPECT_NEAR(r.constraint, -1.8 * 3.0, 1e-12);
  // Moving away from everything: no constraint (c = 0 wherever vp = 0 and s >= 0).
  r = Px4ModifyAccelerationSetpoint(p, map, 0.0, 0.0, a_stick, Eigen::Vector2d(-3.0, 0.0));
  EXPECT_DOUBLE_EQ(r.constraint, 0.0);
  // Free bins brake too when the range is short (PR #11866's interference): all free at 10 m,
  // v = 8 along bin 0: s = 10 - 2 - 3.2 = 4.8, Vmax = 3.3, c = 1.8 (3.3 - 8).
  Px4ObstacleMap short_range = FreeMap();
  for (int i = 0; i < kPx4BinCount; ++i) short_range.distance[i] = short_range.max_range[i] = 10.0;
  r = Px4ModifyAccelerationSetpoint(p, short_range, 0.3, 0.0, a_stick, Eigen::Vector2d(8.0, 0.0));
  EXPECT_EQ(r.constraint_bin, 0);  // no age at max range: the same s at t = 0.3
  EXPECT_NEAR(r.constraint, 1.8 * (Px4MaxSpeedFromDistance(8.0, 3.0, 4.8) - 8.0), 1e-12);
}

TEST(Px4CollisionPrevention, StickTermIsGuidedAndScaledTowardTheClosestBin) {
  const Px4Params p;
  const Px4ObstacleMap map = FreeMap({{0, 6.0}});
  // Stick north (bin 0); guidance: i = +-2 costs 2 - 40 - 40 = -78 (best; -2 first) -> bin 70,
  // -10 deg. Closest bin 0 (6 m) faces the guided stick: normal part scaled by S(6) =
  // (4 / 10.526)^2, tangential part (toward 270 deg, free at 40 m) by 1.
  const Px4CpResult r =
      Px4ModifyAccelerationSetpoint(p, map, 0.0, 0.0, {6.0, 0.0}, Eigen::Vector2d::Zero());
  EXPECT_EQ(r.stick_bin, 0);
  EXPECT_EQ(r.guided_bin, 70);
  EXPECT_TRUE(r.feasible);
  EXPECT_DOUBLE_EQ(r.constraint, 0.0);  // at rest
  const double S = std::pow(4.0 / (10.0 / 0.95), 2.0);
  EXPECT_NEAR(r.acceleration.x(), 6.0 * S * std::cos(10.0 * kDeg), 1e-9);
  EXPECT_NEAR(r.acceleration.y(), -6.0 * std::sin(10.0 * kDeg), 1e-9);
  // Closer than keep: the normal part reverses (S = d - keep < 0).
  const Px4CpResult back =
      Px4ModifyAccelerationSetpoint(p, FreeMap({{0, 1.5}}), 0.0, 0.0, {6.0, 0.0}, {0.0, 0.0});
  EXPECT_LT(back.acceleration.x(), 0.0);
  // A stick away from the closest bin passes unchanged.
  const Px4CpResult away =
      Px4ModifyAccelerationSetpoint(p, map, 0.0, 0.0, {-6.0, 0.0}, Eigen::Vector2d::Zero());
  EXPECT_NEAR((away.acceleration - Eigen::Vector2d(-6.0, 0.0)).norm(), 0.0, 1e-12);
  // A released stick passes unchanged (PX4 acts only on a deflected stick).
  const Px4CpResult released =
      Px4ModifyAccelerationSetpoint(p, FreeMap({{0, 1.0}}), 0.0, 0.0, {0.0005, 0.0}, {3.0, 0.0});
  EXPECT_DOUBLE_EQ(released.acceleration.x(), 0.0005);
}

TEST(Px4CollisionPrevention, NoDataStopsAndUnseenBinsDropTheStick) {
  Px4Params p;
  // No data at all: acceleration 0 whatever the stick.
  Px4CpResult r =
      Px4ModifyAccelerationSetpoint(p, Px4ObstacleMap(), 3.0, 0.0, {6.0, 0.0}, {2.0, 0.0});
  EXPECT_FALSE(r.data_present);
  EXPECT_EQ(r.acceleration, Eigen::Vector2d::Zero());
  // Data behind only (bins 18..54, a sensor facing back), never seen ahead.
  Px4ObstacleMap back;
  for (int i = 18; i <= 54; ++i) {
    back.distance[i] = 20.0;
    back.timestamp[i] = 0.0;
    back.max_range[i] = 40.0;
    back.fov[i] = true;
  }
  back.newest = 0.0;
  back.min_distance = 0.5;
  r = Px4ModifyAccelerationSetpoint(p, back, 0.0, 0.0, {6.0, 0.0}, {0.0, 0.0});
  EXPECT_TRUE(r.data_present);
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.acceleration, Eigen::Vector2d::Zero());  // CP_GO_NO_DATA 0: the stick is dropped
  p.cp_go_no_data = true;
  r = Px4ModifyAccelerationSetpoint(p, back, 0.0, 0.0, {6.0, 0.0}, {0.0, 0.0});
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR(r.acceleration.x(), 6.0, 1e-12);  // never seen: allowed
  back.fov[0] = true;                           // seen once, now empty: dropped again
  r = Px4ModifyAccelerationSetpoint(p, back, 0.0, 0.0, {6.0, 0.0}, {0.0, 0.0});
  EXPECT_FALSE(r.feasible);
}

TEST(Px4StickAcceleration, DragSettlesAtTheStickSpeedWithJerkAndTiltLimits) {
  const Px4Params p;
  const double dt = 2e-3;
  const Eigen::Vector2d unit = Px4UnitStick(p, {5.0, 0.0});
  EXPECT_NEAR(unit.x(), 0.5, 1e-15);
  EXPECT_NEAR(Px4UnitStick(p, {30.0, 40.0}).norm(), 1.0, 1e-15);  // limited to unit length
  const Eigen::Vector2d a = Px4StickToAcceleration(p, unit);
  EXPECT_NEAR(a.x(), 3.0, 1e-15);  // 0.5 * 2 * MPC_ACC_HOR
  Px4StickAccelerationState s;
  s = Px4IntegrateStickAcceleration(p, s, unit, a, dt);
  EXPECT_NEAR(s.acceleration.x(), 8.0 * dt, 1e-12);  // the jerk limit on the first tick
  EXPECT_NEAR(s.velocity.x(), 8.0 * dt * dt, 1e-15);
  double max_jerk = 0.0;
  Eigen::Vector2d prev = s.acceleration;
  for (int k = 0; k < 10000; ++k) {  // 20 s
    s = Px4IntegrateStickAcceleration(p, s, unit, a, dt);
    max_jerk = std::max(max_jerk, (s.acceleration - prev).norm() / dt);
    prev = s.acceleration;
  }
  // Equilibrium: 2 A stick = (2 A / V) v -> v = stick * V = 5 m/s.
  EXPECT_NEAR(s.velocity.x(), 5.0, 1e-4);  // time constant V / 2A = 1.67 s
  EXPECT_NEAR(s.velocity.y(), 0.0, 1e-12);
  EXPECT_LE(max_jerk, 8.0 + 1e-9);
  // Release: the brake boost and the zero-crossing rule stop at exactly 0 without reversing.
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  double t_stop = -1.0;
  for (int k = 1; k <= 5000; ++k) {
    s = Px4IntegrateStickAcceleration(p, s, zero, zero, dt);
    ASSERT_GE(s.velocity.x(), 0.0) << k;
    if (s.velocity.x() == 0.0 && t_stop < 0.0) t_stop = k * dt;
  }
  EXPECT_GT(t_stop, 0.0);
  EXPECT_EQ(s.velocity, zero);
  EXPECT_NEAR(s.brake_boost, std::sqrt(10.0), 1e-3);  // max(2, sqrt(MPC_VEL_MANUAL)) after 10 s
  // Measured: from 5 m/s the release stops in 2.55 s (the drag alone, 1.67 s time constant, never
  // would).
  EXPECT_NEAR(t_stop, 2.55, 0.02);
  // Tilt limit: tan(45 deg) g.
  Px4StickAccelerationState fast;
  fast.slew = {-20.0, 0.0};
  fast.acceleration = {-20.0, 0.0};
  fast = Px4IntegrateStickAcceleration(p, fast, unit, {-20.0, 0.0}, dt);
  EXPECT_NEAR(fast.acceleration.norm(), 9.80665, 1e-9);
}

TEST(Px4CollisionPreventionVelocity, LimitsTheSpeedAlongTheGuidedStick) {
  const Px4Params p;
  const Px4ObstacleMap map = FreeMap({{0, 6.0}});
  // Stick 5 m/s north, measured 3 m/s north; guided to bin 70 (-10 deg, as above);
  // bin 0: s = 6 - 2 - 1.2 = 2.8, min(0.95 * 2.8, Vmax(2.8)) / cos(10 deg).
  const Px4CpVelocityResult r =
      Px4ConstrainVelocitySetpoint(p, map, 0.0, 0.0, {5.0, 0.0}, {3.0, 0.0});
  EXPECT_EQ(r.guided_bin, 70);
  EXPECT_EQ(r.limiting_bin, 0);
  const double vmax = std::min(0.95 * 2.8, Px4MaxSpeedFromDistance(8.0, 3.0, 2.8));
  EXPECT_NEAR(r.speed_limit, vmax / std::cos(10.0 * kDeg), 1e-9);
  EXPECT_NEAR(r.velocity.norm(), r.speed_limit, 1e-12);
  EXPECT_NEAR(std::atan2(r.velocity.y(), r.velocity.x()), -10.0 * kDeg, 1e-9);
  // Inside keep: 0 (s clamps at 0).
  EXPECT_DOUBLE_EQ(
      Px4ConstrainVelocitySetpoint(p, FreeMap({{0, 1.9}}), 0.0, 0.0, {5.0, 0.0}, {0.0, 0.0})
          .speed_limit,
      0.0);
  // Nothing ahead within reach: the stick passes (bins at 40 m allow more than 5 m/s).
  const Px4CpVelocityResult free =
      Px4ConstrainVelocitySetpoint(p, FreeMap(), 0.0, 0.0, {5.0, 0.0}, {5.0, 0.0});
  EXPECT_NEAR((free.velocity - Eigen::Vector2d(5.0, 0.0)).norm(), 0.0, 1e-12);
  // Stale map: no movement.
  EXPECT_EQ(Px4ConstrainVelocitySetpoint(p, map, 0.6, 0.0, {5.0, 0.0}, {0.0, 0.0}).velocity,
            Eigen::Vector2d::Zero());
  // The stick's bin empty and seen: 0; never seen with CP_GO_NO_DATA: allowed.
  Px4ObstacleMap hole = FreeMap();
  hole.distance[0] = Px4ObstacleMap::kEmpty;
  hole.distance[1] = hole.distance[71] = Px4ObstacleMap::kEmpty;
  for (int i = 2; i <= 6; ++i) hole.distance[i] = hole.distance[72 - i] = Px4ObstacleMap::kEmpty;
  EXPECT_DOUBLE_EQ(
      Px4ConstrainVelocitySetpoint(p, hole, 0.0, 0.0, {5.0, 0.0}, {0.0, 0.0}).speed_limit, 0.0);
  Px4Params go = p;
  go.cp_go_no_data = true;
  for (int i = 0; i < 7; ++i) hole.fov[i] = hole.fov[(72 - i) % 72] = false;
  EXPECT_NEAR(Px4ConstrainVelocitySetpoint(go, hole, 0.0, 0.0, {5.0, 0.0}, {0.0, 0.0}).speed_limit,
              5.0, 1e-12);
}

TEST(Px4Params, ValidateNamesTheFieldAndTheValue) {
  Px4Params p;
  EXPECT_NO_THROW(p.Validate("avoidance.px4_cp"));
  p.cp_dist = -1.0;  // PX4's "off"
  try {
    p.Validate("avoidance.px4_cp");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "avoidance.px4_cp.cp_dist = -1: must be finite and > 0");
  }
  p = Px4Params();
  p.mpc_tiltmax_air = 90.0;
  EXPECT_THROW(p.Validate("x"), std::invalid_argument);
  p = Px4Params();
  p.band_half_height = 0.0;
  EXPECT_THROW(p.Validate("x"), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
