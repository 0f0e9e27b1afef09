// The law registry (src/mission/law_registry.h) and what CheckMissionRunnable and RunMission
// refuse: an unknown law, a parameter of another law. The "none" law flies into a wall the
// "hua" law stops before.
#include "src/mission/law_registry.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

WorldModel WallWorld() {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(1.0, 60.0, 60.0)));
  world.objects.back().id = 0;
  world.source = "test wall";
  return world;
}

MissionConfig TowardTheWall(const std::string& law) {
  MissionConfig mission;
  mission.world_file = "test wall";
  mission.perception.mode = PerceptionMode::kOracle;
  mission.avoidance.law = law;
  mission.start.p_I = Eigen::Vector3d(-10.0, 0.0, -2.0);
  mission.goal.p_I = Eigen::Vector3d(20.0, 0.0, -2.0);
  mission.pilot.speed = 2.0;
  mission.pilot.goal_I = mission.goal.p_I;
  mission.duration = 15.0;
  return mission;
}

std::string Refusal(const MissionConfig& mission) {
  try {
    CheckMissionRunnable(mission);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(LawRegistry, HoldsThePapersLawNoneAndTheBaselines) {
  std::vector<std::string> names;
  for (const RegisteredLaw& law : LawRegistry()) names.push_back(law.name);
  EXPECT_EQ(names, (std::vector<std::string>{"hua", "none", "px4_cp", "px4_cp_velocity", "ac_avoid",
                                             "cbf", "cbf_composite"}));
  for (const std::string& name : names) EXPECT_EQ(MakeMissionLaw(TowardTheWall(name))->name(), name);
}

TEST(LawRegistry, RefusesAnUnknownLawNamingIt) {
  const std::string error = Refusal(TowardTheWall("px5"));
  EXPECT_NE(error.find("mission.avoidance.law = 'px5'"), std::string::npos) << error;
  EXPECT_NE(error.find("hua, none, px4_cp, px4_cp_velocity, ac_avoid, cbf, cbf_composite"),
            std::string::npos) << error;
  EXPECT_THROW(RunMission(TowardTheWall("px5"), WallWorld()), std::invalid_argument);
}

TEST(LawRegistry, RefusesAParameterOfAnotherLaw) {
  for (const std::string law : {"hua", "none"}) {
    MissionConfig mission = TowardTheWall(law);
    mission.avoidance.law_parameters = {{"margin", "0.5"}};
    const std::string error = Refusal(mission);
    EXPECT_NE(error.find("mission.avoidance." + law + ".margin = '0.5': not a parameter of this law"),
              std::string::npos)
        << error;
  }
  EXPECT_EQ(Refusal(TowardTheWall("none")), "");
}

TEST(LawRegistry, MissionPlatformIsTheMissions) {
  const MissionConfig mission = TowardTheWall("hua");
  const LawPlatform p = MissionLawPlatform(mission);
  EXPECT_DOUBLE_EQ(p.dt_control, mission.stack.dt * mission.stack.control_decimation);
  EXPECT_DOUBLE_EQ(p.sensing_range, SensingRange(mission));
  EXPECT_DOUBLE_EQ(p.perception_period, 0.1);
  EXPECT_DOUBLE_EQ(p.vehicle_radius, 0.35);
  // The default vehicle: T_max / m = 2 g is not the mission's; whatever it is, a = sqrt(a_T^2 - g^2).
  const VehicleParams& v = mission.stack.vehicle;
  const double a_thrust = v.limits.thrust_max / v.mass;
  EXPECT_NEAR(p.max_horizontal_accel, std::sqrt(a_thrust * a_thrust - v.gravity * v.gravity), 1e-12);
}

TEST(LawRegistry, NoneFliesIntoTheWallHuaStopsBefore) {
  const MissionResult none = RunMission(TowardTheWall("none"), WallWorld());
  const MissionResult hua = RunMission(TowardTheWall("hua"), WallWorld());
  EXPECT_EQ(none.law, "none");
  EXPECT_EQ(hua.law, "hua");
  EXPECT_TRUE(none.collided);
  EXPECT_NEAR(none.collision.time, (10.0 - 0.35) / 2.0, 0.6);  // at 2 m/s, prefilter delay aside
  EXPECT_EQ(none.intervention_fraction, 0.0);
  EXPECT_EQ(none.mean_planes, 0.0);
  EXPECT_FALSE(hua.collided);
  EXPECT_GT(hua.min_clearance_m, 0.5);
  EXPECT_EQ(nlohmann::json::parse(MissionSummaryJson(none))["law"], "none");
}

}  // namespace
}  // namespace hoverguard
