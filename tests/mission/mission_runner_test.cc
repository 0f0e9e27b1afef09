// Whole missions in small worlds built here, with the oracle and the full lidar stack.
#include "src/mission/mission_runner.h"

#include <cmath>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "src/mission/mission_report.h"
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

// Runs sharing one PreparedWorld (its ground truth and Embree scene), two at a time on two
// threads, fly bit for bit as each on a world of its own: the shared structures hold no run's state.
TEST(MissionRunnerTest, RunsSharingAPreparedWorldFlyAsOnTheirOwnWorld) {
  MissionConfig lidar = TowardTheWall(3.0, PerceptionMode::kLidar);
  lidar.duration = 8.0;
  MissionConfig other = lidar;
  other.seed = 2;
  const WorldModel world = WallWorld();
  const MissionResult own_a = RunMission(lidar, world), own_b = RunMission(other, world);
  const PreparedWorld prepared(world);
  MissionResult shared_a, shared_b;
  std::thread t([&] { shared_a = RunMission(lidar, prepared); });
  shared_b = RunMission(other, prepared);
  t.join();
  for (const auto& [own, shared] : {std::make_pair(&own_a, &shared_a), std::make_pair(&own_b, &shared_b)}) {
    ASSERT_EQ(own->telemetry.size(), shared->telemetry.size());
    for (std::size_t i = 0; i < own->telemetry.size(); ++i) {
      ASSERT_EQ(own->telemetry[i].p_I, shared->telemetry[i].p_I) << i;
    }
    EXPECT_EQ(own->min_clearance_m, shared->min_clearance_m);
    EXPECT_EQ(own->clearance_queries, shared->clearance_queries);
    EXPECT_EQ(own->perception_errors.samples, shared->perception_errors.samples);
    EXPECT_EQ(own->perception_errors.scored_by_ray, shared->perception_errors.scored_by_ray);
  }
  EXPECT_NE(shared_a.telemetry.back().p_I, shared_b.telemetry.back().p_I);  // two seeds, two runs
  // And an oracle run after them on the same prepared world (its scene already built).
  const MissionConfig oracle = TowardTheWall(3.0, PerceptionMode::kOracle);
  EXPECT_EQ(RunMission(oracle, prepared).min_clearance_m, RunMission(oracle, world).min_clearance_m);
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

// An inner rate loop that the explicit step cannot hold (k_omega dt = 3 > 2 at dt = 10 ms): the
// attitude, then the speed, blow up within a fraction of a second.
MissionConfig Unstable(MissionConfig mission) {
  mission.stack.dt = 0.01;
  mission.stack.control_decimation = 1;
  mission.stack.inner_loop.k_omega = Eigen::Vector3d::Constant(300.0);
  return mission;
}

void ExpectFailedAt(const MissionResult& r, FailureKind kind) {
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(FailureKindName(r.failure.kind), std::string(FailureKindName(kind))) << r.failure.message;
  EXPECT_FALSE(r.collided) << r.collision_object;
  EXPECT_NEAR(r.duration, r.failure.time, 1e-12);
  for (const TelemetrySample& s : r.telemetry) ASSERT_TRUE(s.p_I.allFinite() && s.v_I.allFinite());
}

// Without bounds, in a world with nothing to hit, the state goes non-finite (NaN or overflow).
// (With bounds off next to the wall, the runaway state's swept step crosses the wall: the
// far-away "collision" the speed bound exists to prevent, below.)
TEST(MissionRunnerTest, ADivergingStateIsAFailureNotBadInputNorACollision) {
  MissionConfig mission = Unstable(TowardTheWall(3.0, PerceptionMode::kOracle));
  mission.failure.max_speed_mps = 1e300;
  mission.failure.max_distance_m = 1e300;
  WorldModel empty;
  empty.source = "nothing";
  const MissionResult r = RunMission(mission, empty);
  ExpectFailedAt(r, FailureKind::kDiverged);
  EXPECT_LT(r.failure.time, 1.0);
  EXPECT_NE(r.failure.message.find("not finite"), std::string::npos) << r.failure.message;
  const nlohmann::json s = nlohmann::json::parse(MissionSummaryJson(r));
  EXPECT_EQ(s["failure"]["kind"], "diverged");
  EXPECT_FALSE(s["completed"].get<bool>());
  EXPECT_TRUE(std::isfinite(s["max_speed_mps"].get<double>()));
}

TEST(MissionRunnerTest, TheDefaultSpeedBoundStopsADivergenceFirst) {
  const MissionConfig mission = Unstable(TowardTheWall(3.0, PerceptionMode::kOracle));
  EXPECT_DOUBLE_EQ(MaxSpeedBound(mission), 3.0 * 3.0 + 10.0);  // 3 x stick + 10 m/s, no wind
  const MissionResult r = RunMission(mission, WallWorld());
  ExpectFailedAt(r, FailureKind::kBoundViolated);
  EXPECT_GT(r.max_speed_mps, MaxSpeedBound(mission));  // the violating speed is reported
  EXPECT_NE(r.failure.message.find("failure.max_speed_mps"), std::string::npos) << r.failure.message;
  EXPECT_LT(r.failure.time, 0.5);
}

// A careless pilot without avoidance at 3 m/s into the wall, the speed bound at 2 m/s: the run
// fails when the speed passes 2 m/s, long before the wall, and is not a collision.
TEST(MissionRunnerTest, ASpeedAboveTheBoundFailsTheRunAtThatStep) {
  MissionConfig mission = TowardTheWall(3.0, PerceptionMode::kOracle);
  mission.avoidance.chi.kappa_star = 1e-9;
  mission.avoidance.derive_braking = false;
  mission.avoidance.braking.enabled = false;
  mission.avoidance.clamp_stick_speed = false;
  mission.failure.max_speed_mps = 2.0;
  const MissionResult r = RunMission(mission, WallWorld());
  ExpectFailedAt(r, FailureKind::kBoundViolated);
  EXPECT_GT(r.max_speed_mps, 2.0);
  EXPECT_LT(r.max_speed_mps, 2.0 + 0.05);  // the first step above it
  EXPECT_LT(r.telemetry.back().v_I.norm(), 2.0);
  mission.failure.max_speed_mps = 0.0;  // derived: 19 m/s, never reached: the wall is hit
  EXPECT_TRUE(RunMission(mission, WallWorld()).collided);
}

// A pilot flying away from the world: beyond failure.max_distance_m outside the box of the
// world and the start, the run fails.
TEST(MissionRunnerTest, FlyingFarOutOfTheWorldIsABoundViolation) {
  MissionConfig mission = TowardTheWall(3.0, PerceptionMode::kOracle);
  mission.goal.enabled = false;
  mission.pilot.kind = PilotKind::kProfile;
  mission.pilot.profile_t = {0.0};
  mission.pilot.profile_v = {Eigen::Vector3d(-3.0, 0.0, 0.0)};  // south, away from the wall
  mission.failure.max_distance_m = 5.0;
  const MissionResult r = RunMission(mission, WallWorld());
  ExpectFailedAt(r, FailureKind::kBoundViolated);
  EXPECT_NE(r.failure.message.find("outside the world's bounds"), std::string::npos)
      << r.failure.message;
  // The box's south side is the start, x = -20: the run ends 5 m beyond it.
  EXPECT_LT(r.telemetry.back().p_I.x(), -24.8);
  EXPECT_GT(r.telemetry.back().p_I.x(), -25.0);
}

TEST(MissionRunnerTest, RecordsTheLargestSigmaAndReferenceWithTimeAndPlane) {
  const MissionResult r = RunMission(TowardTheWall(3.0, PerceptionMode::kOracle), WallWorld());
  ASSERT_TRUE(r.completed);
  double sigma = 0.0, xdot_r = 0.0;
  for (const TelemetrySample& s : r.telemetry) {
    sigma = std::max(sigma, s.sigma_max);
    xdot_r = std::max(xdot_r, s.xdot_r_I.norm());
  }
  // Every control tick counts, the telemetry only every 20 ms: at least its maxima.
  EXPECT_GE(r.extremes.sigma_max, sigma);
  EXPECT_LT(r.extremes.sigma_max, sigma + 0.05);
  EXPECT_GE(r.extremes.xdot_r_max, xdot_r);
  EXPECT_LT(r.extremes.xdot_r_max, xdot_r + 0.05);
  EXPECT_GT(r.extremes.sigma_max, 1.5);  // sigma holds the (envelope-limited) stick at the wall
  EXPECT_GE(r.extremes.sigma_max_plane, 0);  // the wall's plane
  EXPECT_GT(r.extremes.sigma_max_time, 0.0);
  EXPECT_LE(r.extremes.sigma_max_time, r.duration);
  const nlohmann::json s = nlohmann::json::parse(MissionSummaryJson(r));
  EXPECT_EQ(s["avoidance"]["sigma_max_mps"]["plane_id"].get<int>(), r.extremes.sigma_max_plane);
  EXPECT_TRUE(s["failure"].is_null());
}

TEST(MissionRunnerTest, LidarPlanesOfAWallAreAllScoredByRayAndNoneIsFalse) {
  MissionConfig mission = TowardTheWall(3.0, PerceptionMode::kLidar);
  mission.duration = 10.0;
  const MissionResult r = RunMission(mission, WallWorld());
  const PerceptionErrors& e = r.perception_errors;
  EXPECT_GT(e.samples, 30);
  EXPECT_EQ(e.scored_by_ray, e.samples);
  EXPECT_EQ(e.false_planes, 0);
  EXPECT_TRUE(std::isnan(e.false_plane_max_error_m));
  EXPECT_LT(e.distance_max_m, 0.2);
  EXPECT_LT(e.angle_max_deg, 5.0);
}

// A valley as one open mesh: the slopes z = -|x| (NED: height |x|, 45 degrees) for |x| <= 8,
// 200 m long. Flying along it off-centre, the stick pushing down into it, the vehicle is held
// within d* of both slopes; the mesh's single closest point is on the nearer one. Both slopes' planes are scored (against the
// surface each one's normal points at), not dropped as "unmatched".
WorldModel Valley() {
  WorldObject valley;
  valley.name = "valley";
  valley.kind = ObjectKind::kMesh;
  TriangleMesh& m = valley.mesh;
  for (double y : {-20.0, 180.0}) {
    for (double x : {-8.0, 0.0, 8.0}) m.vertices_I.emplace_back(x, y, -std::abs(x));
  }
  // Counter-clockwise seen from above (-z, the side the vehicle is on).
  m.triangles = {{0, 4, 1}, {0, 3, 4}, {1, 5, 2}, {1, 4, 5}};
  WorldModel world;
  world.objects.push_back(valley);
  world.source = "test valley";
  return world;
}

TEST(MissionRunnerTest, BothSlopesOfAOnePieceValleyAreScored) {
  MissionConfig mission;
  mission.world_file = "test valley";
  mission.start.p_I = Eigen::Vector3d(0.5, 0.0, -2.0);
  mission.goal.enabled = false;
  mission.pilot.kind = PilotKind::kProfile;  // north at 3 m/s, pushing down into the valley at 1
  mission.pilot.profile_t = {0.0};
  mission.pilot.profile_v = {Eigen::Vector3d(0.0, 3.0, 1.0)};
  mission.duration = 8.0;
  const MissionResult r = RunMission(mission, Valley());
  ASSERT_TRUE(r.completed) << r.failure.message;
  EXPECT_FALSE(r.collided);
  const PerceptionErrors& e = r.perception_errors;
  // Two slopes within d* at (nearly) every update after the first.
  EXPECT_GT(e.samples, static_cast<long>(1.5 * static_cast<double>(r.perception_updates)));
  EXPECT_GT(e.scored_by_ray, e.samples * 9 / 10);
  EXPECT_LE(e.false_planes, e.samples / 20);
  EXPECT_LT(e.distance_p95_m, 0.3);
  EXPECT_LT(e.angle_p95_deg, 10.0);
}

TEST(MissionRunnerTest, OraclePerceptionHasNoPlaneStatisticsNotZero) {
  const MissionResult r = RunMission(TowardTheWall(3.0, PerceptionMode::kOracle), WallWorld());
  EXPECT_EQ(r.perception_errors.samples, 0);
  const nlohmann::json s = nlohmann::json::parse(MissionSummaryJson(r));
  EXPECT_EQ(s["perception"]["samples"].get<long>(), 0);
  EXPECT_TRUE(s["perception"]["angle_p95_deg"].is_null());
  EXPECT_TRUE(s["perception"]["distance_p95_m"].is_null());
}

}  // namespace
}  // namespace hoverguard
