// AC_Avoid's velocity limits (control/ac_avoid_velocity.h) against hand values, including the
// source's known quirks: sequential per-obstacle slides ("edge by edge"), quadrant back-away.
#include "control/ac_avoid_velocity.h"

#include <cmath>

#include <gtest/gtest.h>

#include "control/ac_avoid_math.h"

namespace hoverguard::ac_avoid {
namespace {

const double kC = std::cos(M_PI / 8);

TEST(AcAvoidVelocity, LimitVelocity2DCutsTheComponentTowardTheObstacle) {
  Eigen::Vector2d v(100.0, 0.0);
  EXPECT_DOUBLE_EQ(LimitVelocity2D(1.0, 100.0, v, {1.0, 0.0}, 50.0, 0.002), -50.0);
  EXPECT_TRUE(v.isApprox(Eigen::Vector2d(50.0, 0.0)));
  v = {100.0, 0.0};  // at 45 deg: the component 70.71 is cut to 50, the rest slides
  const Eigen::Vector2d n(std::sqrt(0.5), std::sqrt(0.5));
  LimitVelocity2D(1.0, 100.0, v, n, 50.0, 0.002);
  EXPECT_NEAR(v.dot(n), 50.0, 1e-9);
  EXPECT_NEAR(v.x() - v.y(), 100.0, 1e-9);  // the tangential part is kept
  v = {-100.0, 0.0};  // moving away: untouched
  EXPECT_DOUBLE_EQ(LimitVelocity2D(1.0, 100.0, v, {1.0, 0.0}, 0.0, 0.002), 0.0);
}

TEST(AcAvoidVelocity, LimitVelocity3DSubtractsTheMarginAlongTheVelocity) {
  AvoidSettings s;  // margin 200 cm, kP 1, A 100
  Eigen::Vector3d v(100.0, 0.0, 0.0);
  LimitVelocity3D(s, v, {300.0, 0.0, 0.0});  // d = 100 cm: 100 cm/s allowed
  EXPECT_TRUE(v.isApprox(Eigen::Vector3d(100.0, 0.0, 0.0)));
  LimitVelocity3D(s, v, {250.0, 0.0, 0.0});  // d = 50: 50
  EXPECT_TRUE(v.isApprox(Eigen::Vector3d(50.0, 0.0, 0.0)));
  v = {100.0, 0.0, 0.0};
  LimitVelocity3D(s, v, {150.0, 0.0, 0.0});  // inside the margin: d = 0, nothing toward it
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  // Climbing at 45 deg: only 200 / sqrt 2 of the margin lies horizontally.
  v = {100.0, 0.0, 100.0};
  LimitVelocity3D(s, v, {200.0, 0.0, 0.0});
  EXPECT_NEAR(v.x(), 200.0 - 200.0 / std::sqrt(2.0), 1e-9);
  EXPECT_DOUBLE_EQ(v.z(), 100.0);  // obstacle level: no vertical limit
}

TEST(AcAvoidVelocity, LimitVelocity3DLimitsClimbTowardAnObstacleAbove) {
  AvoidSettings s;  // kP_z 1, A_z 250 cm/s^2: linear up to 250 cm
  Eigen::Vector3d v(0.0, 0.0, 100.0);
  LimitVelocity3D(s, v, {0.0, 0.0, 250.0});  // dist_z = 250 - 200 = 50
  EXPECT_DOUBLE_EQ(v.z(), 50.0);
  v = {0.0, 0.0, -100.0};  // descending away from it: untouched
  LimitVelocity3D(s, v, {0.0, 0.0, 250.0});
  EXPECT_DOUBLE_EQ(v.z(), -100.0);
  v = {0.0, 0.0, -100.0};  // descending toward one below, inside the margin: stopped
  LimitVelocity3D(s, v, {0.0, 0.0, -150.0});
  EXPECT_DOUBLE_EQ(v.z(), 0.0);
}

TEST(AcAvoidVelocity, SequentialSlidesLeaveAnEarlierObstacleViolated) {
  // The "fence approached edge by edge" complaint: each obstacle cuts the velocity as it comes;
  // a later cut along a normal more than 90 deg from an earlier one re-adds speed toward the
  // earlier obstacle. Two obstacles 106 deg apart, 20 cm/s allowed toward each:
  const Eigen::Vector2d n1(0.6, 0.8), n2(0.6, -0.8);
  Eigen::Vector2d v(100.0, 0.0);
  const double limit = 20.0;  // MaxSpeed(1, 100, 20) = 20
  LimitVelocity2D(1.0, 100.0, v, n1, limit, 0.0);
  EXPECT_NEAR(v.dot(n1), limit, 1e-9);
  LimitVelocity2D(1.0, 100.0, v, n2, limit, 0.0);
  EXPECT_NEAR(v.dot(n2), limit, 1e-9);
  EXPECT_NEAR(v.dot(n1), 34.34, 0.01);  // obstacle 1's limit of 20 exceeded by 72 %
}

TEST(AcAvoidVelocity, QuadrantsDropAxisAlignedBackAwayAndSumTheMaxima) {
  Quadrants q;
  q.Add({-57.0, 0.0});    // exactly along -x: in no quadrant (is_positive / is_negative false)
  q.Add({-57.0, 1e-9});
  EXPECT_TRUE(q.Sum().isZero());
  q.Add({-40.0, 30.0});
  q.Add({-30.0, 50.0});   // same quadrant: per-component maxima (-40, 50)
  q.Add({-20.0, -10.0});  // quadrant 3
  EXPECT_TRUE(q.Sum().isApprox(Eigen::Vector2d(-60.0, 40.0)));
}

// A face dead ahead at 1.5 m: obstacles 22, 23, 16 (the cup), the middle one 1.5 cos 22.5 ahead.
ProximityBoundary FaceAhead(double distance) {
  ProximityBoundary b = InitialBoundary();
  SetFace(b, {2, 0}, distance, 0.0, 0.25);
  return b;
}

TEST(AcAvoidVelocity, BackAwayFromAFaceAheadComesFromTheCupSides) {
  const AvoidSettings s;
  const ProximityBoundary b = FaceAhead(1.5);
  const ProximityResult p = AdjustVelocityProximity(s, b, 0.0, Eigen::Vector3d::Zero());
  EXPECT_EQ(p.obstacles, 3);
  // Each obstacle is 150 cos 22.5 = 138.6 cm away: breach 61.4 cm > 10 cm. Back-away speed
  // get_max_speed(1, 0.4 * 100, 61.4) = sqrt(80 (61.4 - 20)) = 57.55 cm/s away from each. The one
  // straight ahead points along -x and is dropped (no quadrant); the two at +-45 deg fall in
  // quadrants 2 and 3 and sum to 2 * 57.55 cos 45 = 81.4 cm/s straight back.
  const double breach = 200.0 - 150.0 * kC;
  const double speed = std::sqrt(2.0 * 40.0 * (breach - 20.0));
  EXPECT_NEAR(p.backup_cms.x(), -2.0 * speed * std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(p.backup_cms.y(), 0.0, 1e-6);
  EXPECT_NEAR(p.backup_cms.z(), 0.0, 1e-12);
  // adjust_velocity passes that earth-frame sum through find_max_quadrant_velocity once more: at
  // yaw 0 it lies exactly along -x and is dropped, so the vehicle does not back away at all.
  const AdjustResult level = AdjustVelocity(s, b, 0.0, Eigen::Vector3d::Zero(), {}, 5.0);
  EXPECT_FALSE(level.backing_up);
  EXPECT_TRUE(level.velocity_cms.isZero());
  // At yaw 10 deg the same back-away (earth frame) is off the axes: kept, capped at
  // AVOID_BACKUP_SPD = 75 cm/s; from rest, limit_accel lets the output move AVOID_ACCEL_MAX dt =
  // 300 * 0.002 = 0.6 cm/s in the first call.
  const double yaw = 10.0 * M_PI / 180.0;
  const Eigen::Vector3d back_dir(-std::cos(yaw), -std::sin(yaw), 0.0);
  const AdjustResult r = AdjustVelocity(s, b, yaw, Eigen::Vector3d::Zero(), {}, 5.0);
  EXPECT_TRUE(r.backing_up);
  EXPECT_TRUE(r.velocity_cms.isApprox(0.6 * back_dir, 1e-9)) << r.velocity_cms.transpose();
  EXPECT_DOUBLE_EQ(r.next.last_limit_time, 5.0);
  // 200 calls later the output has ramped to the cap (0.6 per call: 125 calls).
  AdjustResult k = r;
  for (int i = 1; i < 200; ++i) {
    k = AdjustVelocity(s, b, yaw, Eigen::Vector3d::Zero(), k.next, 5.0 + 0.002 * i);
  }
  EXPECT_TRUE(k.velocity_cms.isApprox(75.0 * back_dir, 1e-9)) << k.velocity_cms.transpose();
}

TEST(AcAvoidVelocity, NoBackAwayWithinTheDeadZone) {
  const AvoidSettings s;
  const ProximityBoundary b = FaceAhead(2.1);  // 2.1 cos 22.5 = 1.94 m: breach 6 cm < 10 cm
  const ProximityResult p = AdjustVelocityProximity(s, b, 0.0, Eigen::Vector3d::Zero());
  EXPECT_TRUE(p.backup_cms.isZero());
}

TEST(AcAvoidVelocity, SlideTowardAFaceAheadFollowsTheSqrtController) {
  AvoidSettings s;
  s.accel_max_cmss = 0.0;  // no output rate limit: the slide alone
  // 4 cos 22.5 = 3.70 m ahead: d = 169.6 cm, sqrt(2 100 (169.6 - 50)) = 154.6 cm/s allowed.
  const ProximityBoundary b = FaceAhead(4.0);
  const AdjustResult r = AdjustVelocity(s, b, 0.0, {200.0, 0.0, 0.0}, {}, 0.0);
  EXPECT_NEAR(r.velocity_cms.x(), std::sqrt(200.0 * (400.0 * kC - 250.0)), 1e-6);
  EXPECT_NEAR(r.velocity_cms.x(), 154.63, 0.01);
  EXPECT_NEAR(r.velocity_cms.y(), 0.0, 1e-9);
  // Farther (5 m: d = 262 cm) 205.9 cm/s is allowed: 200 passes untouched.
  const AdjustResult far = AdjustVelocity(s, FaceAhead(5.0), 0.0, {200.0, 0.0, 0.0}, {}, 0.0);
  EXPECT_EQ(far.velocity_cms, Eigen::Vector3d(200.0, 0.0, 0.0));
}

TEST(AcAvoidVelocity, TheBoundaryTurnsWithTheVehicle) {
  AvoidSettings s;
  s.accel_max_cmss = 0.0;
  const ProximityBoundary b = FaceAhead(3.0);  // d = 3 cos 22.5 - 2 = 0.77 m ahead of the nose
  // Nose east (yaw 90 deg): flying north is along the face's side, east is into it.
  const AdjustResult north = AdjustVelocity(s, b, M_PI / 2, {100.0, 0.0, 0.0}, {}, 0.0);
  const AdjustResult east = AdjustVelocity(s, b, M_PI / 2, {0.0, 100.0, 0.0}, {}, 0.0);
  EXPECT_NEAR(east.velocity_cms.y(), 300.0 * kC - 200.0, 1e-6);  // linear zone: kP d = 77 cm/s
  // Along the face's side the cup's diagonal (45 deg off, d = 77 cm) allows 77 cm/s toward it,
  // more than the 70.7 cm/s the northward 100 cm/s has along it: untouched.
  EXPECT_EQ(north.velocity_cms, Eigen::Vector3d(100.0, 0.0, 0.0));
}

TEST(AcAvoidVelocity, AccelLimitContinuesFromThePreviousOutputAndRestartsAfter200ms) {
  AvoidSettings s;
  const ProximityBoundary b = FaceAhead(3.0);
  const Eigen::Vector3d stick(200.0, 0.0, 0.0);
  AccelLimitState recent;
  recent.prev_avoid_vel_cms = {120.0, 0.0, 0.0};
  recent.last_limit_time = 0.9;  // 100 ms ago: continue from 120 cm/s
  const AdjustResult a = AdjustVelocity(s, b, 0.0, stick, recent, 1.0);
  EXPECT_NEAR(a.velocity_cms.x(), 120.0 - 0.6, 1e-9);
  recent.last_limit_time = 0.7;  // 300 ms ago: restart from the input, 200 cm/s
  const AdjustResult c = AdjustVelocity(s, b, 0.0, stick, recent, 1.0);
  EXPECT_NEAR(c.velocity_cms.x(), 200.0 - 0.6, 1e-9);
}

TEST(AcAvoidVelocity, NothingNearLeavesTheVelocityAndTheStateAlone) {
  const AvoidSettings s;
  const ProximityBoundary b = FaceAhead(30.0);
  AccelLimitState state;
  state.last_limit_time = 0.5;
  const AdjustResult r = AdjustVelocity(s, b, 0.0, {200.0, 50.0, -30.0}, state, 1.0);
  EXPECT_EQ(r.velocity_cms, Eigen::Vector3d(200.0, 50.0, -30.0));
  EXPECT_FALSE(r.backing_up);
  EXPECT_DOUBLE_EQ(r.next.last_limit_time, 0.5);
}

}  // namespace
}  // namespace hoverguard::ac_avoid
