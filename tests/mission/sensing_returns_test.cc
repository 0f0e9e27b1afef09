// The returns perception delivers to laws that read ranges (control/perceived_obstacles.h):
// the lidar chain's are its scan's returned points; the oracle's a noise-free scan of the true
// world along the same rays. Against a wall x = 0: every point lies on it.
#include <cmath>

#include <gtest/gtest.h>

#include "sensing/embree_scene.h"
#include "src/mission/lidar_sensing.h"
#include "src/mission/mission_config.h"
#include "src/mission/oracle_sensing.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

WorldModel WallWorld() {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(1.0, 60.0, 60.0)));
  world.objects.back().id = 0;
  return world;
}

struct Fixture {
  Fixture() : world(WallWorld()), scene(world, Single()) {}
  static EmbreeSceneConfig Single() {
    EmbreeSceneConfig c;
    c.threads = 1;
    return c;
  }
  WorldModel world;
  EmbreeScene scene;
  PerceptionConfig config;
};

const Eigen::Vector3d kP(-3.0, 0.0, -2.0);

TEST(SensingReturns, OracleReturnsAreANoiseFreeScanOfTheTrueWorld) {
  Fixture f;
  const OracleSensing planes_only(f.world, 5.0, f.config.oracle);
  EXPECT_FALSE(planes_only.CanDeliverReturns());
  auto state = planes_only.Initial();
  EXPECT_FALSE(planes_only.Update(*state, 0.0, kP, Eigen::Quaterniond::Identity()).returns.valid);

  const OracleSensing oracle(f.world, 5.0, f.config.oracle, &f.scene, f.config.lidar);
  ASSERT_TRUE(oracle.CanDeliverReturns());
  state = oracle.Initial();
  const PerceptionUpdate u = oracle.Update(*state, 0.0, kP, Eigen::Quaterniond::Identity());
  ASSERT_TRUE(u.returns.valid);
  ASSERT_EQ(u.planes.size(), 1u);  // the planes are the oracle's as ever
  EXPECT_NEAR(u.planes[0].Distance(kP), 3.0, 1e-9);
  ASSERT_NE(oracle.LastScan(*state), nullptr);
  // Half of the 28,800 rays point forward; those within the wall's extent hit it (the wall
  // spans +-30 m at 3 m: all but the steepest), each exactly on x = 0.
  EXPECT_GT(u.returns.points_L.size(), 10000u);
  EXPECT_EQ(u.returns.points_L.size(), oracle.LastScan(*state)->return_count);
  for (const Eigen::Vector3f& p : u.returns.points_L) {
    ASSERT_NEAR(u.returns.origin_I.x() + p.x(), 0.0, 1e-3);
  }
  EXPECT_DOUBLE_EQ(u.returns.max_range, f.config.lidar.max_range);
  EXPECT_LT(u.returns.min_elevation_rad, 0.0);
  EXPECT_GT(u.returns.max_elevation_rad, 0.0);
}

TEST(SensingReturns, LidarReturnsAreTheScansOnlyWhenAsked) {
  Fixture f;
  f.config.lidar.noise = LidarNoise{};  // exact ranges: the points lie on the wall
  const LidarSensing without(f.scene, f.config, 2.5, 1, false);
  auto state = without.Initial();
  EXPECT_FALSE(without.Update(*state, 0.0, kP, Eigen::Quaterniond::Identity()).returns.valid);

  const LidarSensing with(f.scene, f.config, 2.5, 1, true);
  state = with.Initial();
  const PerceptionUpdate u = with.Update(*state, 0.0, kP, Eigen::Quaterniond::Identity());
  ASSERT_TRUE(u.returns.valid);
  const LidarScan* scan = with.LastScan(*state);
  ASSERT_NE(scan, nullptr);
  EXPECT_EQ(u.returns.points_L.size(), scan->return_count);
  EXPECT_EQ(u.return_count, scan->return_count);
  EXPECT_GT(u.returns.points_L.size(), 10000u);
  for (const Eigen::Vector3f& p : u.returns.points_L) {
    ASSERT_NEAR(u.returns.origin_I.x() + p.x(), 0.0, 1e-3);
  }
  // The same rays as the oracle's noise-free scan.
  const OracleSensing oracle(f.world, 5.0, f.config.oracle, &f.scene, f.config.lidar);
  auto oracle_state = oracle.Initial();
  EXPECT_EQ(oracle.Update(*oracle_state, 0.0, kP, Eigen::Quaterniond::Identity())
                .returns.points_L.size(),
            u.returns.points_L.size());
}

}  // namespace
}  // namespace hoverguard
