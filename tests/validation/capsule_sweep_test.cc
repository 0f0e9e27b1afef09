// Tests of GroundTruth::SweptCollide with the attitude known (ground_truth.h (c')): a capsule's
// swept check against dense sampling of the exact shape along the step. Sound: every step along
// which some sampled pose touches is flagged. Tight: no step whose sampled poses all stay more
// than twice the tilt ((length / 2) theta) plus 1 mm clear is flagged (the bounding-sphere check
// flags steps up to length / 2 away).

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "src/validation/ground_truth.h"
#include "src/world/generators.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

WorldModel Clutter() {
  WorldModel world;
  world.source = "test";
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vector3d(1.0, 0.0, 0.0);
  world.objects.push_back(MakeBox("slab", pose, Vector3d(0.2, 4.0, 4.0)));
  pose.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  pose.translation() = Vector3d(-1.0, 1.0, 0.5);
  world.objects.push_back(MakeBox("tilted", pose, Vector3d(1.0, 0.5, 1.5)));
  WorldObject sheet;  // an open quad: no inside
  sheet.name = "sheet";
  sheet.mesh.vertices_I = {{0, -3, -2}, {0, -1, -2}, {0, -1, 2}, {0, -3, 2}};
  sheet.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  world.objects.push_back(sheet);
  for (std::size_t i = 0; i < world.objects.size(); ++i) world.objects[i].id = static_cast<int>(i);
  return world;
}

TEST(CapsuleSweep, ALevelCapsuleBesideAWallIsNotFlaggedThoughItsBoundingSphereOverlapsIt) {
  const GroundTruth truth(Clutter());
  const VehicleShape capsule = VehicleShape::Capsule(0.25, 0.8, BodyAxis::kZ);  // bounding 0.65
  // Axis vertical, 0.5 m from the slab's face at x = 0.9, sliding along y: 0.25 m clear.
  const Vector3d p0(0.4, -0.2, 0.0), p1(0.4, -0.191, 0.0);
  const Quaterniond level = Quaterniond::Identity();
  EXPECT_TRUE(truth.SweptCollide(capsule, p0, p1, 1e-6).collides);  // (c): the bounding sphere
  const CollisionCheck refined = truth.SweptCollide(capsule, p0, p1, level, 1e-6, 0.0);
  EXPECT_FALSE(refined.collides);
  EXPECT_NEAR(refined.radius, 0.25 + 1e-6 + 0.5 * 0.009 / 5, 1e-15);  // h = 9 mm / 5
  // Tipped by 60 degrees toward the slab it reaches it: the refined check flags it too.
  const Quaterniond tipped(Eigen::AngleAxisd(M_PI / 3, Vector3d::UnitY()));
  EXPECT_TRUE(truth.Collide(capsule, p1, tipped).collides);
  EXPECT_TRUE(truth.SweptCollide(capsule, p0, p1, tipped, 1e-6, 0.0).collides);
  // A sphere gets (c) whatever its attitude.
  const VehicleShape sphere = VehicleShape::Sphere(0.35);
  EXPECT_EQ(truth.SweptCollide(sphere, p0, p1, tipped, 1e-6, 0.3).radius, 0.35 + 1e-6);
}

TEST(CapsuleSweep, CatchesAThinSheetCrossedWithinOneStep) {
  const GroundTruth truth(Clutter());
  const VehicleShape capsule = VehicleShape::Capsule(0.25, 0.8, BodyAxis::kZ);
  // Axis vertical, crossing the sheet at x = 0 between y = -3 and -1 in one 0.8 m step.
  const Vector3d p0(-0.4, -2.0, 0.0), p1(0.4, -2.0, 0.0);
  const Quaterniond q1 = Quaterniond::Identity();
  EXPECT_FALSE(truth.Collide(capsule, p0, q1).collides);
  EXPECT_FALSE(truth.Collide(capsule, p1, q1).collides);
  const CollisionCheck swept = truth.SweptCollide(capsule, p0, p1, q1, 0.0, 0.0);
  ASSERT_TRUE(swept.collides);
  EXPECT_EQ(swept.FirstObjectId(), 2);
}

TEST(CapsuleSweep, IsSoundAndTightAgainstDenselySampledPosesOnRandomSteps) {
  const GroundTruth truth(Clutter());
  std::mt19937_64 rng(3);
  int touching = 0, clear_flagged_by_bounding_sphere = 0, margin_steps = 0;
  for (int i = 0; i < 3000; ++i) {
    const VehicleShape capsule =
        VehicleShape::Capsule(Uniform(rng, 0.1, 0.3), Uniform(rng, 0.2, 1.0), i % 2 ? BodyAxis::kX : BodyAxis::kZ);
    const Vector3d p0(Uniform(rng, -2.5, 2.0), Uniform(rng, -3.5, 2.5), Uniform(rng, -1.5, 1.5));
    const Vector3d p1 = p0 + Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)) * Uniform(rng, 0.0, 0.05);
    const Quaterniond q0(Eigen::AngleAxisd(Uniform(rng, 0, M_PI),
                                           Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)).normalized()));
    // A constant-rate turn about a random axis through the angle theta: the exact bound.
    const double theta = Uniform(rng, 0.0, 0.05);
    const Eigen::AngleAxisd turn(theta, Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)).normalized());
    const Quaterniond q1 = q0 * Quaterniond(turn);
    bool touches = false;
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 400; ++k) {  // the exact shape along the step, 400 sub-steps
      const double s = k / 400.0;
      const Quaterniond q = q0 * Quaterniond(Eigen::AngleAxisd(s * theta, turn.axis()));
      const Vector3d p = p0 + s * (p1 - p0);
      touches = touches || truth.Collide(capsule, p, q).collides;
      nearest = std::min(nearest, truth.ShapeClearance(capsule, p, q, 2.0));
    }
    const CollisionCheck swept = truth.SweptCollide(capsule, p0, p1, q1, 0.0, theta);
    if (touches) {
      ++touching;
      EXPECT_TRUE(swept.collides) << i;  // sound
    }
    // Tight: flagged only within the margin (beyond the capsule's radius) plus the tilt of a
    // surface (a covering segment has the end's axis, the shape at its point its own), plus how
    // far 400 samples can miss (the step moves a point of the shape by at most
    // |chord| + length / 2 theta, sampled every 1/400 of it).
    const double margin = swept.radius - capsule.radius;
    const double tilt = 0.5 * capsule.length * theta;
    const double sampling = ((p1 - p0).norm() + tilt) / 400.0;
    if (swept.collides) {
      EXPECT_LE(nearest, margin + tilt + sampling + 1e-12) << i;
      if (nearest > 0.0) ++margin_steps;
    }
    EXPECT_LE(margin, 0.5 * capsule.length * theta + 1e-3 + 1e-12);
    if (!touches && nearest > margin + tilt + sampling && truth.SweptCollide(capsule, p0, p1, 0.0).collides) {
      ++clear_flagged_by_bounding_sphere;
    }
  }
  EXPECT_GT(touching, 100);                        // the sample reaches contacts
  EXPECT_GT(clear_flagged_by_bounding_sphere, 100);  // which (c) would have called collisions
  RecordProperty("margin_steps", margin_steps);
}

}  // namespace
}  // namespace hoverguard
