// Whole missions in small worlds built here, with the oracle and the full lidar stack.
#include "src/mission/mission_runner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "src/world/generators.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

// A 1 m thick wall whose face toward the start is the plane x = 0 (n0 = -e1), 60 m x 60 m.
WorldModel WallWorld() {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(1.0, 60.0, 60.0)));
  world.objects.back().id = 0;
  world.source = "test wall";
  return world;
}

// A careless pilot at `speed` toward a goal behind the wall, from 20 m in front of it.
MissionConfig TowardTheWall(double speed, PerceptionMode mode) {
  MissionConfig mission;
  mission.world_file = "test wall";
  mission.perception.mode = mode;
  mission.start.p_I = Eigen::Vector3d(-20.0, 0.0, -2.0);
  mission.goal.p_I = Eigen::Vector3d(20.0, 0.0, -2.0);
  mission.pilot.kind = PilotKind::kCareless;
  mission.pilot.speed = speed;
  mission.pilot.goal_I = mission.goal.p_I;
  mission.duration = 20.0;
  return mission;
}

double Distance(const TelemetrySample& s) { return -s.p_I.x(); }

TEST(MissionRunnerTest, OracleStopsACarelessPilotShortOfTheWall) {
  const MissionResult r = RunMission(TowardTheWall(3.0, PerceptionMode::kOracle), WallWorld());
  ASSERT_TRUE(r.completed);
  EXPECT_FALSE(r.collided);
  EXPECT_FALSE(r.goal_reached);
  EXPECT_GT(r.min_clearance_m, 0.5);
  // The last second: at rest in front of the wall, where sigma balances the stick.
  const TelemetrySample& last = r.telemetry.back();
  EXPECT_LT(last.v_I.norm(), 0.1);
  EXPECT_GT(Distance(last), r.braking.stop_distance);
  EXPECT_LT(Distance(last), 3.0);  // within d*: the avoidance law holds it
  EXPECT_NEAR(last.sigma_sum, last.limited_I.norm(), 0.05);  // x_dot_r = 0: sigma = eta
}

TEST(MissionRunnerTest, CollidesWithoutAvoidanceAndReportsTheFirstContact) {
  MissionConfig mission = TowardTheWall(3.0, PerceptionMode::kOracle);
  mission.avoidance.chi.kappa_star = 1e-9;  // chi ~ 0: no avoidance
  mission.avoidance.braking.enabled = false;
  mission.avoidance.derive_braking = false;
  mission.avoidance.clamp_stick_speed = false;
  const MissionResult r = RunMission(mission, WallWorld());
  ASSERT_TRUE(r.collided);
  EXPECT_EQ(r.collision.object_id, 0);
  EXPECT_EQ(r.collision_object, "wall");
  // The sphere (0.35 m) touches x = 0 when its centre reaches -0.35; the run stops there.
  EXPECT_GE(r.collision.p_I.x(), -0.35);
  EXPECT_LT(r.collision.p_I.x(), -0.35 + 3.5 * mission.stack.dt);
  EXPECT_NEAR(r.collision.time, r.duration, 1e-9);
  EXPECT_LE(r.min_clearance_m, 1e-6);
}

TEST(MissionRunnerTest, SameSeedSameRunDifferentSeedDifferentNoise) {
  MissionConfig mission = TowardTheWall(3.0, PerceptionMode::kLidar);
  mission.duration = 8.0;  // planes come within range after ~4 s
  const WorldModel world = WallWorld();
  const MissionResult a = RunMission(mission, world), b = RunMission(mission, world);
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  for (std::size_t i = 0; i < a.telemetry.size(); ++i) {
    ASSERT_EQ(a.telemetry[i].p_I, b.telemetry[i].p_I) << i;
  }
  mission.seed = 2;
  const MissionResult c = RunMission(mission, world);
  EXPECT_NE(a.telemetry.back().p_I, c.telemetry.back().p_I);
}

TEST(MissionRunnerTest, LidarStackStopsTheVehicleLikeTheOracle) {
  const WorldModel world = WallWorld();
  const MissionResult lidar = RunMission(TowardTheWall(3.0, PerceptionMode::kLidar), world);
  const MissionResult oracle = RunMission(TowardTheWall(3.0, PerceptionMode::kOracle), world);
  EXPECT_FALSE(lidar.collided);
  EXPECT_GT(lidar.perception_errors.samples, 50);
  EXPECT_LT(lidar.perception_errors.angle_p95_deg, 3.0);
  EXPECT_LT(lidar.perception_errors.distance_p95_m, 0.1);
  EXPECT_NEAR(Distance(lidar.telemetry.back()), Distance(oracle.telemetry.back()), 0.15);
}

// The braking envelope: every stick speed, up to far beyond what the vehicle can stop from in
// its sensing range, is safe, because the stick is clamped to MaxSafeStickSpeed and its approach
// speed to the envelope.
TEST(MissionRunnerTest, NoStickSpeedCollidesWithTheEnvelope) {
  const WorldModel world = WallWorld();
  for (double speed : {2.0, 5.0, 8.0, 15.0}) {
    const MissionResult r = RunMission(TowardTheWall(speed, PerceptionMode::kOracle), world);
    EXPECT_FALSE(r.collided) << speed;
    EXPECT_GT(r.min_clearance_m, 0.0) << speed;
    // The velocity loop overshoots a step from rest by ~12% (measured); the envelope's latency
    // term covers it.
    EXPECT_LE(r.max_speed_mps, 1.15 * r.max_safe_stick_speed_mps) << speed;
  }
}

}  // namespace
}  // namespace hoverguard
