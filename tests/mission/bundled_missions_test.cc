// Every bundled mission (worlds/missions/) flown to its end with the full lidar stack and with
// oracle planes: none collides, and each does what its file says it shows.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

MissionResult Fly(const std::string& name, PerceptionMode mode) {
  MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/" + name + ".yaml");
  mission.perception.mode = mode;
  MissionResult r = RunMission(mission, LoadWorld(mission.world_file));
  // No bundled mission comes near its failure bounds (speed, distance from the world).
  EXPECT_TRUE(r.completed) << name << ": " << r.failure.message;
  return r;
}

class BundledMission : public ::testing::TestWithParam<PerceptionMode> {};

TEST_P(BundledMission, ForestReachesItsGoalWithoutCollision) {
  const MissionResult r = Fly("forest", GetParam());
  EXPECT_FALSE(r.collided) << r.collision_object;
  EXPECT_TRUE(r.goal_reached);
  EXPECT_GT(r.min_clearance_m, 0.5);
  EXPECT_GT(r.intervention_fraction, 0.1);  // the trunks were avoided, not missed
}

TEST_P(BundledMission, WallHoldsTheVehicleInFrontOfTheWall) {
  const MissionResult r = Fly("wall", GetParam());
  EXPECT_FALSE(r.collided);
  EXPECT_FALSE(r.goal_reached);
  const TelemetrySample& last = r.telemetry.back();
  EXPECT_LT(last.v_I.norm(), 0.1);        // at rest while the stick pushes at 6 m/s
  EXPECT_GT(last.stick_I.x(), 5.9);
  EXPECT_GT(-last.p_I.x(), 1.0);          // d of the centre to the face at x = 0
  EXPECT_LT(-last.p_I.x(), 2.5);          // within d*
}

TEST_P(BundledMission, CorridorSlidesRoundTheCornerToItsGoal) {
  const MissionResult r = Fly("corridor", GetParam());
  EXPECT_FALSE(r.collided) << r.collision_object;
  EXPECT_TRUE(r.goal_reached);
  EXPECT_GT(r.min_clearance_m, 0.2);
}

TEST_P(BundledMission, RoomIsFlownAboutWithoutCollision) {
  const MissionResult r = Fly("room", GetParam());
  EXPECT_FALSE(r.collided) << r.collision_object;
  EXPECT_NEAR(r.duration, 30.0, 1e-9);
  EXPECT_GT(r.min_clearance_m, 0.1);
}

// The divergence issue's reproductions: the bundled forest and wall missions with dynamics and
// control at 100 Hz and an inner-loop gain the explicit step cannot hold (k_omega dt = 2.5, 3).
// The state blows up within 0.2 s. Before, k_omega = 300 threw "p_I = (nan, nan, nan): must be
// finite" from the ground truth (reported as bad input), and k_omega = 250 "collided" with a
// trunk 1.9 km away (wall: 3 km away). Now each is a failed run, never a collision.
MissionResult FlyUnstable(const std::string& name, double k_omega, bool bounds) {
  const std::string path = std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/" + name + ".yaml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf() << "\ntiming: {dt: 0.01, control_rate_hz: 100}\ncontroller: {k_omega: "
       << k_omega << "}\n";
  if (!bounds) text << "failure: {max_speed_mps: 1.0e300, max_distance_m: 1.0e300}\n";
  const MissionConfig mission = LoadMissionFromString(
      text.str(), path, std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions");
  // Without the bounds the runaway state is flown in open air: over the forest the judge finds
  // it, a numerically exploding 4 km under the ground sheet, inside the ground's solid (a
  // collision, rightly) before it overflows.
  return RunMission(mission, bounds ? LoadWorld(mission.world_file) : WorldModel{});
}

void ExpectFailure(const MissionResult& r, FailureKind kind) {
  EXPECT_FALSE(r.completed);
  EXPECT_STREQ(FailureKindName(r.failure.kind), FailureKindName(kind)) << r.failure.message;
  EXPECT_FALSE(r.collided) << r.collision_object << " at " << r.collision.p_I.transpose();
  EXPECT_LT(r.failure.time, 0.5);
  EXPECT_NEAR(r.duration, r.failure.time, 1e-12);
}

TEST(DivergingMission, ForestAtKOmega300IsAFailureNotBadInput) {
  ExpectFailure(FlyUnstable("forest", 300, true), FailureKind::kBoundViolated);
  ExpectFailure(FlyUnstable("forest", 300, false), FailureKind::kDiverged);  // NaN or overflow, open air
}

TEST(DivergingMission, ForestAtKOmega250IsAFailureNotAFarAwayCollision) {
  const MissionResult r = FlyUnstable("forest", 250, true);
  ExpectFailure(r, FailureKind::kBoundViolated);
  EXPECT_NE(r.failure.message.find("failure.max_speed_mps"), std::string::npos) << r.failure.message;
}

TEST(DivergingMission, WallAtKOmega250IsAFailureNotAFarAwayCollision) {
  // (With the bounds off, the runaway state's swept step, 190 m away and 110 m up, crosses the
  // wall's plane: the "collision". The speed bound catches the state long before.)
  ExpectFailure(FlyUnstable("wall", 250, true), FailureKind::kBoundViolated);
}

INSTANTIATE_TEST_SUITE_P(Perception, BundledMission,
                         ::testing::Values(PerceptionMode::kLidar, PerceptionMode::kOracle),
                         [](const ::testing::TestParamInfo<PerceptionMode>& info) {
                           return std::string(PerceptionModeName(info.param));
                         });

}  // namespace
}  // namespace hoverguard
