// The lidar planes at the house's features (building_model.h), open loop: the perception of a
// mission (scan -> local map -> planes -> tracker, its 10 Hz rate and 2 cm noise) along a fixed,
// straight, level pass toward each feature at 3, 6 and 10 m/s that stops at a standoff and hovers
// there 2 s, scored at every update against the true planes as a mission scores them
// (PlaneScoringObserver). No law and no controller fly it, so the poses do not depend on the
// planes: a change to the plane extraction moves these figures and nothing else, where the closed-
// loop flights of house_flights_test move with their trajectories (issue 8 item 7, issue 15).
// Each pass is flown over the ground and, to tell the two apart, over no ground (the house alone).
// Measured: without the ground every feature but the window's rim (5.8-6.5 deg) is within the 5 deg
// target at every speed; over the ground, at 6 and 10 m/s, the p95 reaches 34-61 deg at four of
// the five (0.3-0.4 m at the window and the garden wall): curved planes on the map's ground rings
// of earlier scans, strips too narrow for a planar fit (README, "Verdicts on real-world
// geometry"). The closed-loop flights of the same approaches stay within 1.5-13.5 deg
// (house_flights_test), most likely because the law slows them near the house (not traced). The
// asserted figures are those reached, rounded up.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "src/mission/lidar_sensing.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/mission/plane_scoring_observer.h"
#include "src/world/generators.h"
#include "src/world/world_loader.h"
#include "tests/scratch_dir.h"
#include "tests/verdicts/building_model.h"

namespace hoverguard::verdicts {
namespace {

namespace fs = std::filesystem;

struct Reached {  // the worst over the three speeds, rounded up
  double angle_p95_deg, distance_p95_m;
};

struct Pass {
  const char* name;
  Eigen::Vector3d from, toward;  // house frame (NED, the south-west corner at the origin)
  double standoff;               // [m] the pass stops this far short of `toward`
  Reached house_alone, over_ground;
};

// The closed-loop flights' approaches (house_flights_test), straight at the feature. No false
// plane on any pass.
const Pass kPasses[] = {
    {"window", {-12, 4, -1.6}, {0, 4, -1.6}, 2.0, {6.6, 0.035}, {51.3, 0.31}},  // the recessed pane
    {"door", {5, 20, -1.2}, {5, 8, -1.2}, 2.0, {4.5, 0.03}, {37.0, 0.03}},      // the recessed leaf
    {"corner", {18, 16, -2.0}, {10, 8, -2.0}, 2.5, {1.2, 0.046}, {34.5, 0.053}}, // north-east corner
    {"eave", {5, -12, -2.4}, {5, 0, -2.4}, 1.5, {3.0, 0.012}, {3.1, 0.015}},    // under the eave
    {"garden", {-12, 12, -1.0}, {-4, 12, -1.0}, 2.0, {0.1, 0.003}, {60.7, 0.42}}, // the one-sided quad
};

constexpr double kHoverSeconds = 2.0;

// The house world, with or without its ground, and a mission over it that only its perception is
// taken from.
MissionConfig HouseMission(const fs::path& dir, bool ground) {
  std::ofstream(dir / "house.obj") << HouseObj(BuildingModelOptions{});
  std::ofstream(dir / "world.yaml")
      << "name: house\nobjects:\n"
      << (ground ? "  - {type: ground, z: 0, size: 120, center: [5, 4]}\n" : "")
      << "  - {type: mesh, name: house, path: house.obj, frame: y_up, split: file}\n";
  std::ofstream(dir / "mission.yaml") << "name: house_open_loop\nworld: world.yaml\nduration: 1\nseed: 3\n"
                                      << "start: {position: [-12, 4, -1.6], yaw: 0}\n"
                                      << "perception: {mode: lidar}\n";
  return LoadMission((dir / "mission.yaml").string());
}

PerceptionErrors FlyPass(const MissionConfig& mission, const PreparedWorld& world, const Pass& pass,
                         double speed) {
  const double d_star = mission.avoidance.chi.d_star;
  const LidarSensing perception(world.scene(), mission.perception, d_star, DeriveSeed(mission.seed, 1),
                                false);
  PlaneScoringObserver scoring(world.truth(), world.world(), mission);
  std::unique_ptr<PerceptionState> state = perception.Initial();
  const Eigen::Vector3d direction = (pass.toward - pass.from).normalized();
  const double length = (pass.toward - pass.from).norm() - pass.standoff;
  const double period = 1.0 / mission.perception.lidar.rate_hz;
  RigidBodyState body;
  body.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(direction.y(), direction.x()),
                                                   Eigen::Vector3d::UnitZ()));
  const int updates = static_cast<int>(std::ceil((length / speed + kHoverSeconds) / period));
  for (int k = 0; k <= updates; ++k) {
    const double t = k * period;
    body.p_I = pass.from + std::min(speed * t, length) * direction;
    const PerceptionUpdate update = perception.Update(*state, t, body.p_I, body.q_IB);
    scoring.OnPerception(PerceptionEvent{t, body, update, perception.LastScan(*state)});
  }
  return scoring.Errors();
}

using Case = std::tuple<int, bool>;  // pass index, over the ground

class HousePlanesOpenLoop : public ::testing::TestWithParam<Case> {};

TEST_P(HousePlanesOpenLoop, ScoresAtTheFeature) {
  const auto& [index, ground] = GetParam();
  const Pass& pass = kPasses[index];
  const Reached& reached = ground ? pass.over_ground : pass.house_alone;
  const testing::ScratchDir dir(std::string("open_loop_") + pass.name + (ground ? "_ground" : ""));
  const MissionConfig mission = HouseMission(dir.path(), ground);
  const PreparedWorld world(std::make_shared<const WorldModel>(LoadWorld(mission.world_file)));
  for (const double speed : {3.0, 6.0, 10.0}) {
    const PerceptionErrors e = FlyPass(mission, world, pass, speed);
    std::printf("open loop %s%s at %.0f m/s: scored %ld (false %ld), p95 %.2f deg %.3f m, max %.2f deg\n",
                pass.name, ground ? " over the ground" : "", speed, e.samples, e.false_planes,
                e.angle_p95_deg, e.distance_p95_m, e.angle_max_deg);
    EXPECT_GT(e.samples, 20) << speed;
    EXPECT_EQ(e.false_planes, 0) << speed;
    EXPECT_LE(e.angle_p95_deg, reached.angle_p95_deg) << speed;
    EXPECT_LE(e.distance_p95_m, reached.distance_p95_m) << speed;
  }
}

INSTANTIATE_TEST_SUITE_P(House, HousePlanesOpenLoop,
                         ::testing::Combine(::testing::Range(0, 5), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(kPasses[std::get<0>(info.param)].name) +
                                  (std::get<1>(info.param) ? "_over_ground" : "_house_alone");
                         });

}  // namespace
}  // namespace hoverguard::verdicts
