// The collision monitor against closed-form geometry: a sphere vehicle and axis-aligned walls.
#include "src/mission/collision_monitor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "src/world/primitives.h"

namespace hoverguard {
namespace {

// A wall whose face toward -x is at x = 0, `thickness` thick, 20 m x 20 m.
WorldModel Wall(double thickness) {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5 * thickness, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(thickness, 20.0, 20.0)));
  world.objects.back().id = 0;
  return world;
}

ValidationConfig Config() {
  ValidationConfig config;
  config.shape = VehicleShape::Sphere(0.35);
  return config;
}

const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();

TEST(CollisionMonitorTest, MeasuresTheSphereClearance) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  const CollisionMonitor monitor(truth, Config(), 30.0);
  CollisionMonitorState state;
  EXPECT_NEAR(monitor.Measure(&state, 0.0, Eigen::Vector3d(-2.0, 0.0, 0.0)), 1.65, 1e-9);
  EXPECT_NEAR(state.min_clearance, 1.65, 1e-9);
  EXPECT_EQ(state.min_clearance_object, 0);
}

TEST(CollisionMonitorTest, DetectsTheFirstTouchingStepOfAStraightApproach) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  const CollisionMonitor monitor(truth, Config(), 30.0);
  CollisionMonitorState state;
  const double v = 5.0, dt = 1e-3;
  Eigen::Vector3d p(-3.0, 0.0, 0.0);
  monitor.Measure(&state, 0.0, p);
  CollisionEvent event;
  double t = 0.0;
  bool hit = false;
  while (!hit && t < 2.0) {
    const Eigen::Vector3d p1 = p + Eigen::Vector3d(v * dt, 0.0, 0.0);
    t += dt;
    hit = monitor.CheckStep(&state, t, dt, p, v, p1, kLevel, v, &event);
    p = p1;
  }
  ASSERT_TRUE(hit);
  // Contact when the centre reaches x = -0.35: 2.65 m at 5 m/s = 0.53 s, within one step.
  EXPECT_NEAR(event.time, 0.53, dt + 1e-9);
  EXPECT_GE(event.p_I.x(), -0.35 - 1e-9);
  EXPECT_LT(event.p_I.x() - v * dt, -0.35);
  EXPECT_EQ(event.object_id, 0);
  // Far from the wall the skip rule proved most steps safe.
  EXPECT_LT(state.checked_steps, state.steps / 2);
}

TEST(CollisionMonitorTest, SweptCheckCatchesAThinWallCrossedWithinOneStep) {
  const WorldModel world = Wall(0.02);
  const GroundTruth truth(world);
  // A small, fast vehicle: 5 cm radius, 0.5 m step, both end poses clear of the wall.
  ValidationConfig config = Config();
  config.shape = VehicleShape::Sphere(0.05);
  const Eigen::Vector3d p0(-0.25, 0.0, 0.0), p1(0.27, 0.0, 0.0);
  CollisionEvent event;
  {
    const CollisionMonitor monitor(truth, config, 30.0);
    CollisionMonitorState state;
    monitor.Measure(&state, 0.0, p0);
    EXPECT_TRUE(monitor.CheckStep(&state, 0.01, 0.01, p0, 52.0, p1, kLevel, 52.0, &event));
    EXPECT_TRUE(event.swept_only);
  }
  config.swept = false;
  const CollisionMonitor no_swept(truth, config, 30.0);
  CollisionMonitorState state;
  no_swept.Measure(&state, 0.0, p0);
  EXPECT_FALSE(no_swept.CheckStep(&state, 0.01, 0.01, p0, 52.0, p1, kLevel, 52.0, &event));
}

TEST(CollisionMonitorTest, SkipRuleGivesTheSameMinimumClearanceAsCheckingEveryStep) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  ValidationConfig every = Config();
  every.skip_rule = false;
  const CollisionMonitor skipping(truth, Config(), 30.0), checking(truth, every, 30.0);
  CollisionMonitorState a, b;
  const double dt = 1e-3;
  auto position = [](double t) {  // approaches to 0.4 m of the wall's face and backs off
    return Eigen::Vector3d(-2.75 - 2.0 * std::cos(0.5 * t), std::sin(t), 0.0);
  };
  skipping.Measure(&a, 0.0, position(0.0));
  checking.Measure(&b, 0.0, position(0.0));
  CollisionEvent event;
  for (int k = 0; k < 12000; ++k) {
    const double t0 = k * dt, t1 = t0 + dt;
    const double v0 = (position(t0 + 1e-6) - position(t0)).norm() / 1e-6;
    const double v1 = (position(t1 + 1e-6) - position(t1)).norm() / 1e-6;
    EXPECT_FALSE(skipping.CheckStep(&a, t1, dt, position(t0), v0, position(t1), kLevel, v1, &event));
    EXPECT_FALSE(checking.CheckStep(&b, t1, dt, position(t0), v0, position(t1), kLevel, v1, &event));
  }
  // The closest approach, 0.75 - 0.35 = 0.40 m at t = 2 pi, measured by both.
  EXPECT_NEAR(b.min_clearance, 0.40, 1e-5);
  EXPECT_NEAR(a.min_clearance, b.min_clearance, 1e-5);
  EXPECT_EQ(b.checked_steps, 12000);
  EXPECT_LT(a.checked_steps, 3000);
}

TEST(CollisionMonitorTest, OpenSpaceIsQueriedOncePerMetreNotEveryStep) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  const CollisionMonitor monitor(truth, Config(), 30.0);  // clearance_radius 5 m
  CollisionMonitorState state;
  const double v = 1.0, dt = 1e-3;
  Eigen::Vector3d p(-20.0, 0.0, 0.0);
  monitor.Measure(&state, 0.0, p);
  CollisionEvent event;
  for (int k = 1; k <= 10000; ++k) {  // 10 m toward the wall, ending 10 m from it
    const Eigen::Vector3d p1 = p + Eigen::Vector3d(v * dt, 0.0, 0.0);
    EXPECT_FALSE(monitor.CheckStep(&state, k * dt, dt, p, v, p1, kLevel, v, &event));
    p = p1;
  }
  EXPECT_EQ(state.checked_steps, 0);
  EXPECT_LE(state.clearance_queries, 12);  // about one per metre travelled (plus the margin)
  EXPECT_TRUE(std::isinf(state.min_clearance));  // nothing ever came within 5 m
}

}  // namespace
}  // namespace hoverguard
