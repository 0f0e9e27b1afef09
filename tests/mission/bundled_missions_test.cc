// Every bundled mission (worlds/missions/) flown to its end with the full lidar stack and with
// oracle planes: none collides, and each does what its file says it shows.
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
  return RunMission(mission, LoadWorld(mission.world_file));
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

INSTANTIATE_TEST_SUITE_P(Perception, BundledMission,
                         ::testing::Values(PerceptionMode::kLidar, PerceptionMode::kOracle),
                         [](const ::testing::TestParamInfo<PerceptionMode>& info) {
                           return std::string(PerceptionModeName(info.param));
                         });

}  // namespace
}  // namespace hoverguard
