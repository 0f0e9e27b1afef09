// The collision monitor against closed-form geometry (a sphere vehicle, axis-aligned walls, an
// open sheet) and against itself: the skip rule must give the verdict and minimum clearance of
// checking every step, also driven by the real dynamics at the edge of the acceleration bound.
#include "src/mission/collision_monitor.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "src/vehicle/rigid_body_dynamics.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;

// A wall whose face toward -x is at x = 0, `thickness` thick, 20 m x 20 m.
WorldModel Wall(double thickness) {
  WorldModel world;
  world.source = "wall";
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vector3d(0.5 * thickness, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Vector3d(thickness, 20.0, 20.0)));
  world.objects.back().id = 0;
  return world;
}

// An open sheet: one quad in x = 0, 20 m x 20 m, no thickness, no inside.
WorldModel Sheet() {
  WorldModel world;
  world.source = "sheet";
  WorldObject sheet;
  sheet.name = "sheet";
  sheet.mesh.vertices_I = {{0, -10, -10}, {0, 10, -10}, {0, 10, 10}, {0, -10, 10}};
  sheet.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  world.objects.push_back(sheet);
  return world;
}

ValidationConfig Config() {
  ValidationConfig config;
  config.shape = VehicleShape::Sphere(0.35);
  return config;
}

const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();

CollisionMonitor Monitor(const GroundTruth& truth, const ValidationConfig& config) {
  return CollisionMonitor(truth, config, VehicleParams(), Vector3d::Zero());
}

// A kinematic step from p0 to p1 (hover thrust).
StepMotion Step(double t, double dt, const Vector3d& p0, const Vector3d& p1) {
  StepMotion s;
  s.t = t;
  s.dt = dt;
  s.p0_I = p0;
  s.v0_I = (p1 - p0) / dt;
  s.p1_I = p1;
  s.thrust = VehicleParams().mass * VehicleParams().gravity;
  return s;
}

TEST(CollisionMonitorTest, MeasuresTheSphereClearance) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  const CollisionMonitor monitor = Monitor(truth, Config());
  CollisionMonitorState state;
  EXPECT_NEAR(monitor.Measure(&state, 0.0, Vector3d(-2.0, 0.0, 0.0), kLevel), 1.65, 1e-9);
  EXPECT_NEAR(state.min_clearance, 1.65, 1e-9);
  EXPECT_EQ(state.min_clearance_object, 0);
}

TEST(CollisionMonitorTest, MeasuresACapsulesOwnClearanceNotItsBoundingSpheres) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  ValidationConfig config = Config();
  config.shape = VehicleShape::Capsule(0.25, 0.8, BodyAxis::kZ);  // bounding radius 0.65
  const CollisionMonitor monitor = Monitor(truth, config);
  CollisionMonitorState state;
  // Level (axis along z, parallel to the wall) 0.5 m from it: 0.25 m clear, though the
  // bounding sphere would overlap the wall by 0.15 m.
  EXPECT_NEAR(monitor.Measure(&state, 0.0, Vector3d(-0.5, 0.0, 0.0), kLevel), 0.25, 1e-9);
  EXPECT_NEAR(state.min_clearance, 0.25, 1e-9);
}

TEST(CollisionMonitorTest, ACapsuleSlidingBesideAWallIsNotACollision) {
  // Level, 0.5 m from the wall (0.25 m clear), sliding along it at 5 m/s for 0.5 s: every step
  // is checked (the bounding sphere overlaps the wall, so nothing is ever proven clear), and
  // the swept check, tested from the attitude, must not call the bounding sphere's overlap a
  // collision.
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  ValidationConfig config = Config();
  config.shape = VehicleShape::Capsule(0.25, 0.8, BodyAxis::kZ);  // bounding radius 0.65
  const CollisionMonitor monitor = Monitor(truth, config);
  CollisionMonitorState state;
  Vector3d p(-0.5, -1.0, 0.0);
  monitor.Measure(&state, 0.0, p, kLevel);
  CollisionEvent event;
  for (int k = 1; k <= 500; ++k) {
    const Vector3d p1 = p + Vector3d(0.0, 5e-3, 0.0);
    StepMotion step = Step(k * 1e-3, 1e-3, p, p1);
    step.w0_B = Vector3d(0.0, 0.0, 0.3);  // a slow yaw: the axis stays vertical
    ASSERT_FALSE(monitor.CheckStep(&state, step, &event)) << k;
    p = p1;
  }
  EXPECT_EQ(state.checked_steps, 500);
  EXPECT_NEAR(state.min_clearance, 0.25, 1e-9);
}

TEST(CollisionMonitorTest, DetectsTheFirstTouchingStepOfAStraightApproach) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  const CollisionMonitor monitor = Monitor(truth, Config());
  CollisionMonitorState state;
  const double v = 5.0, dt = 1e-3;
  Vector3d p(-3.0, 0.0, 0.0);
  monitor.Measure(&state, 0.0, p, kLevel);
  CollisionEvent event;
  double t = 0.0;
  bool hit = false;
  while (!hit && t < 2.0) {
    const Vector3d p1 = p + Vector3d(v * dt, 0.0, 0.0);
    t += dt;
    hit = monitor.CheckStep(&state, Step(t, dt, p, p1), &event);
    p = p1;
  }
  ASSERT_TRUE(hit);
  // Contact when the centre reaches x = -0.35: 2.65 m at 5 m/s = 0.53 s, within one step.
  EXPECT_NEAR(event.time, 0.53, dt + 1e-9);
  EXPECT_GE(event.p_I.x(), -0.35 - 1e-9);
  EXPECT_LT(event.p_I.x() - v * dt, -0.35);
  EXPECT_EQ(event.object_id, 0);
  EXPECT_NEAR(event.contact_I.x(), 0.0, 1e-12);  // on the wall's face
  EXPECT_LE(state.min_clearance, 0.0);
  EXPECT_EQ(state.contact_episodes, 1);
  // Far from the wall the skip rule proved most steps safe.
  EXPECT_LT(state.checked_steps, state.steps / 2);
}

TEST(CollisionMonitorTest, AContactAlwaysLeavesANonPositiveMinimumClearance) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  // clearance_radius below the vehicle's radius: the queries see nothing, the contact does.
  ValidationConfig config = Config();
  config.clearance_radius = 0.1;
  const CollisionMonitor monitor = Monitor(truth, config);
  CollisionMonitorState state;
  monitor.Measure(&state, 0.0, Vector3d(-1.0, 0, 0), kLevel);
  CollisionEvent event;
  Vector3d p(-1.0, 0, 0);
  bool hit = false;
  for (int k = 1; k <= 1000 && !hit; ++k) {
    const Vector3d p1 = p + Vector3d(0.002, 0, 0);
    hit = monitor.CheckStep(&state, Step(k * 1e-3, 1e-3, p, p1), &event);
    p = p1;
  }
  ASSERT_TRUE(hit);
  EXPECT_LE(state.min_clearance, 0.0);
  EXPECT_GT(state.min_clearance, -0.002 - 1e-9);
  // Starting deep inside the (closed, proven) wall: the centre is the contact, the clearance is
  // minus the depth minus the radius.
  CollisionMonitorState inside;
  const CollisionMonitor standard = Monitor(truth, Config());
  standard.Measure(&inside, 0.0, Vector3d(0.5, 0, 0), kLevel);
  EXPECT_NEAR(inside.min_clearance, -0.85, 1e-12);
  ASSERT_TRUE(standard.CheckStep(&inside, Step(1e-3, 1e-3, Vector3d(0.5, 0, 0), Vector3d(0.501, 0, 0)), &event));
  EXPECT_TRUE(event.inside);
  EXPECT_NEAR((event.contact_I - Vector3d(0.501, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(CollisionMonitorTest, SweptCheckCatchesAThinWallCrossedWithinOneStepAndMeasuresThere) {
  const WorldModel world = Wall(0.02);
  const GroundTruth truth(world);
  // A small, fast vehicle: 5 cm radius, 0.52 m step, both end poses clear of the wall.
  ValidationConfig config = Config();
  config.shape = VehicleShape::Sphere(0.05);
  const Vector3d p0(-0.25, 0.0, 0.0), p1(0.27, 0.0, 0.0);
  CollisionEvent event;
  {
    const CollisionMonitor monitor = Monitor(truth, config);
    CollisionMonitorState state;
    monitor.Measure(&state, 0.0, p0, kLevel);
    EXPECT_TRUE(monitor.CheckStep(&state, Step(0.01, 0.01, p0, p1), &event));
    EXPECT_TRUE(event.swept_only);
    // The contact is on the wall, and the clearance recorded there is <= 0 (the chord crosses
    // the wall: -radius - the path's deviation bound), not the end poses' 0.2 m.
    EXPECT_GE(event.contact_I.x(), -1e-12);
    EXPECT_LE(event.contact_I.x(), 0.02 + 1e-12);
    EXPECT_LE(state.min_clearance, -0.05);
    EXPECT_GT(state.min_clearance, -0.06);
    EXPECT_NEAR(state.min_clearance_time, 0.01 * 0.25 / 0.52, 0.01 * 0.02 / 0.52 + 1e-12);
  }
  config.swept = false;
  const CollisionMonitor no_swept = Monitor(truth, config);
  CollisionMonitorState state;
  no_swept.Measure(&state, 0.0, p0, kLevel);
  EXPECT_FALSE(no_swept.CheckStep(&state, Step(0.01, 0.01, p0, p1), &event));
}

TEST(CollisionMonitorTest, FlyingOnAfterAContactCountsEveryEpisodeAndItsTime) {
  // Through a 1 m wall at 5 m/s, back out, and through again: the sphere overlaps the wall
  // while its centre is within x in [-0.35, 1.35], 0.34 s per pass.
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  ValidationConfig config = Config();
  config.stop_on_collision = false;
  const CollisionMonitor monitor = Monitor(truth, config);
  CollisionMonitorState state;
  const double dt = 1e-3;
  const auto x = [](double t) { return 0.5 - 2.5 * std::cos(2.0 * t); };  // 5 m/s peak
  Vector3d p(x(0.0), 0, 0);
  monitor.Measure(&state, 0.0, p, kLevel);
  CollisionEvent event;
  long expected_steps = 0, entries = 0;
  bool inside_before = false;
  for (int k = 1; k <= 6000; ++k) {
    const Vector3d p1(x(k * dt), 0, 0);
    const bool hit = monitor.CheckStep(&state, Step(k * dt, dt, p, p1), &event);
    // Brute force: the chord's nearest point to the slab [0, 1] within 0.35 m.
    const double lo = std::min(p.x(), p1.x()), hi = std::max(p.x(), p1.x());
    const bool touching = hi >= -0.35 && lo <= 1.35;
    EXPECT_EQ(hit, touching) << k;
    expected_steps += touching;
    entries += touching && !inside_before;
    inside_before = touching;
    p = p1;
    EXPECT_TRUE(std::isfinite(state.min_clearance));
  }
  EXPECT_GE(entries, 3);
  EXPECT_EQ(state.contact_episodes, entries);
  EXPECT_EQ(state.colliding_steps, expected_steps);
  EXPECT_NEAR(state.contact_time, expected_steps * dt, 1e-9);
  // Deepest at the wall's middle, 0.5 m from both faces: -0.5 - 0.35 (inside the proven box).
  EXPECT_NEAR(state.min_clearance, -0.85, 1e-3);
}

TEST(CollisionMonitorTest, AnOpenSheetHasNoInsideAndItsCrossingIsAContact) {
  const WorldModel world = Sheet();
  const GroundTruth truth(world);
  const CollisionMonitor monitor = Monitor(truth, Config());
  CollisionMonitorState state;
  // Behind the sheet (the side its winding calls inside), 2 m from it: 1.65 m clear.
  EXPECT_NEAR(monitor.Measure(&state, 0.0, Vector3d(2.0, 0, 0), kLevel), 1.65, 1e-12);
  CollisionEvent event;
  Vector3d p(2.0, 0, 0);
  bool hit = false;
  for (int k = 1; k <= 1000 && !hit; ++k) {
    const Vector3d p1 = p - Vector3d(0.004, 0, 0);  // 4 m/s toward -x
    hit = monitor.CheckStep(&state, Step(k * 1e-3, 1e-3, p, p1), &event);
    p = p1;
    if (!hit) { EXPECT_GT(state.min_clearance, 0.0); }
  }
  ASSERT_TRUE(hit);
  EXPECT_NEAR(p.x(), 0.35, 0.004 + 1e-9);
  EXPECT_LE(state.min_clearance, 0.0);
}

TEST(CollisionMonitorTest, SkipRuleGivesTheSameMinimumClearanceAsCheckingEveryStep) {
  const WorldModel world = Wall(1.0);
  const GroundTruth truth(world);
  ValidationConfig every = Config();
  every.skip_rule = false;
  const CollisionMonitor skipping = Monitor(truth, Config()), checking = Monitor(truth, every);
  CollisionMonitorState a, b;
  const double dt = 1e-3;
  auto position = [](double t) {  // approaches to 0.4 m of the wall's face and backs off
    return Vector3d(-2.75 - 2.0 * std::cos(0.5 * t), std::sin(t), 0.0);
  };
  skipping.Measure(&a, 0.0, position(0.0), kLevel);
  checking.Measure(&b, 0.0, position(0.0), kLevel);
  CollisionEvent event;
  for (int k = 0; k < 12000; ++k) {
    const double t0 = k * dt, t1 = t0 + dt;
    EXPECT_FALSE(skipping.CheckStep(&a, Step(t1, dt, position(t0), position(t1)), &event));
    EXPECT_FALSE(checking.CheckStep(&b, Step(t1, dt, position(t0), position(t1)), &event));
  }
  // The closest approach, 0.75 - 0.35 = 0.40 m at t = 2 pi, measured by both.
  EXPECT_NEAR(b.min_clearance, 0.40, 1e-5);
  EXPECT_EQ(a.min_clearance, b.min_clearance);
  EXPECT_EQ(a.min_clearance_time, b.min_clearance_time);
  EXPECT_EQ(b.checked_steps, 12000);
  EXPECT_LT(a.checked_steps, 3000);
}

// The real dynamics at the edge of the acceleration bound: limits off, thrust 8 m g, a 30 m/s
// wind, drag five times the default, 40 m/s, tilted 70 degrees, spinning; past a wall and a
// pillar, and (second case) into the pillar.
struct Flight {
  bool collided = false;
  double first_time = -1, min_clearance = 0, min_time = 0;
  long checked = 0, steps = 0, colliding = 0;
  double max_bound = 0;
};

Flight Fly(const WorldModel& world, bool skip, const Vector3d& start, const Vector3d& v0) {
  VehicleParams vehicle;
  vehicle.limits.enabled = false;
  vehicle.aero.drag_area = 0.2;
  const Vector3d wind(0, 30, 0);
  const RigidBodyDynamics dynamics(vehicle);
  const GroundTruth truth(world);
  ValidationConfig config = Config();
  config.skip_rule = skip;
  config.stop_on_collision = false;
  const CollisionMonitor monitor(truth, config, vehicle, wind);
  CollisionMonitorState state;
  RigidBodyState body;
  body.p_I = start;
  body.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(70.0 * M_PI / 180.0, Vector3d::UnitY()));
  body.v_B = body.q_IB.conjugate() * v0;
  body.w_B = Vector3d(0.5, -1.0, 2.0);
  ActuatorInput input{8.0 * vehicle.mass * vehicle.gravity, Vector3d(0.01, -0.02, 0.0)};
  monitor.Measure(&state, 0.0, body.p_I, body.q_IB);
  Flight out;
  const double dt = 1e-3;
  for (int k = 0; k < 3000; ++k) {
    StepMotion step;
    step.p0_I = body.p_I;
    step.v0_I = body.VelocityInertial();
    step.thrust = input.thrust;
    input.thrust = (k / 100) % 2 ? 2.0 * vehicle.mass * vehicle.gravity : 8.0 * vehicle.mass * vehicle.gravity;
    step.thrust = input.thrust;
    body = dynamics.Step(body, input, wind, dt);
    step.t = (k + 1) * dt;
    step.dt = dt;
    step.p1_I = body.p_I;
    step.q1_IB = body.q_IB;
    CollisionEvent event;
    if (monitor.CheckStep(&state, step, &event) && !out.collided) {
      out.collided = true;
      out.first_time = event.time;
    }
  }
  out.min_clearance = state.min_clearance;
  out.min_time = state.min_clearance_time;
  out.checked = state.checked_steps;
  out.steps = state.steps;
  out.colliding = state.colliding_steps;
  out.max_bound = state.max_acceleration_bound;
  return out;
}

TEST(CollisionMonitorTest, SkipRuleMatchesEveryStepChecksAtTheEdgeOfTheAccelerationBound) {
  // Where the flight goes in an empty world, then boxes beside that path every 0.25 s: 5 cm
  // clear of the sphere (a near miss) or 10 cm into it (a hit).
  WorldModel empty;
  empty.source = "empty";
  std::vector<Vector3d> path, across;  // positions, and a direction across the velocity
  {
    VehicleParams vehicle;
    vehicle.limits.enabled = false;
    vehicle.aero.drag_area = 0.2;
    const RigidBodyDynamics dynamics(vehicle);
    RigidBodyState body;
    body.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(70.0 * M_PI / 180.0, Vector3d::UnitY()));
    body.v_B = body.q_IB.conjugate() * Vector3d(40, 0, -5);
    body.w_B = Vector3d(0.5, -1.0, 2.0);
    ActuatorInput input{0.0, Vector3d(0.01, -0.02, 0.0)};
    for (int k = 0; k < 3000; ++k) {
      input.thrust = ((k / 100) % 2 ? 2.0 : 8.0) * vehicle.mass * vehicle.gravity;
      body = dynamics.Step(body, input, Vector3d(0, 30, 0), 1e-3);
      if ((k + 1) % 250 == 0) {
        path.push_back(body.p_I);
        across.push_back(body.VelocityInertial().cross(Vector3d::UnitZ()).normalized());
      }
    }
  }
  for (const double gap : {0.05, -0.10}) {
    WorldModel world;
    world.source = "edge";
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; i < path.size(); ++i) {
      // A unit cube with a face across `across`: its face parallel to the path.
      const Vector3d n = (i % 2 ? 1.0 : -1.0) * across[i];
      pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitX(), n).toRotationMatrix();
      pose.translation() = path[i] + (0.5 + 0.35 + gap) * n;
      world.objects.push_back(MakeBox("box" + std::to_string(i), pose, Vector3d(1, 1, 1)));
      world.objects.back().id = static_cast<int>(i);
    }
    const Flight skip = Fly(world, true, Vector3d::Zero(), Vector3d(40, 0, -5));
    const Flight every = Fly(world, false, Vector3d::Zero(), Vector3d(40, 0, -5));
    EXPECT_EQ(skip.collided, gap < 0.0);
    EXPECT_EQ(skip.collided, every.collided);
    EXPECT_EQ(skip.first_time, every.first_time);
    EXPECT_EQ(skip.colliding, every.colliding);
    EXPECT_EQ(skip.min_clearance, every.min_clearance);
    EXPECT_EQ(skip.min_time, every.min_time);
    EXPECT_EQ(every.checked, every.steps);
    EXPECT_LT(skip.checked, every.checked / 4);
    EXPECT_GT(skip.max_bound, 8.0 * 9.81 + 2 * 9.81);  // beyond the old fixed 6 g
    if (gap > 0.0) { EXPECT_NEAR(skip.min_clearance, gap, 0.03); }
  }
}

}  // namespace
}  // namespace hoverguard
