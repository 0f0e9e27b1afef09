// Plane scoring against the true surface (src/mission/plane_scoring.h): analytic cases on flat
// faces, a one-piece mesh whose second face is not its closest point, georeferenced coordinates,
// and the sphere-traced ray against a brute-force ray-triangle intersection.
#include "src/mission/plane_scoring.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "src/mission/oracle_perception.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

constexpr double kDStar = 3.0, kReach = 6.5;

Eigen::Isometry3d At(const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = t;
  return pose;
}

// A 1 m thick wall whose face toward -x is the plane x = origin.x, 10 m x 10 m.
WorldModel Wall(const Eigen::Vector3d& origin) {
  WorldModel world;
  world.objects.push_back(MakeBox("wall", At(origin + Eigen::Vector3d(0.5, 0, 0)), {1, 10, 10}));
  world.objects.back().id = 0;
  return world;
}

// The true planes at p: the oracle's tangent plane of every surface within d* + 1 m.
PerceptionUpdate TruePlanes(const WorldModel& world, const Eigen::Vector3d& p) {
  OraclePerception oracle(world, kDStar + 1.0);
  return oracle.Update(0.0, p);
}

// The plane with unit normal n at distance d from p, and its contact p - d n.
void AddPlane(PerceptionUpdate* u, int id, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d) {
  Plane plane;
  plane.id = id;
  plane.n_I = n.normalized();
  plane.c = p.dot(plane.n_I) - d;
  u->planes.push_back(plane);
  u->contacts_I.push_back(p - d * plane.n_I);
}

void ExpectWallScores(const Eigen::Vector3d& origin) {
  const WorldModel world = Wall(origin);
  const GroundTruth truth(world);
  const Eigen::Vector3d p = origin + Eigen::Vector3d(-2, 0, 0);
  const double tilt = 30.0 * M_PI / 180.0;
  PerceptionUpdate u;
  AddPlane(&u, 1, p, {-1, 0, 0}, 2.0);                                     // exact
  AddPlane(&u, 2, p, {-std::cos(tilt), std::sin(tilt), 0}, 2.0);          // 30 deg off
  AddPlane(&u, 3, p, {1, 0, 0}, 1.0);                                      // facing away: false
  AddPlane(&u, 4, p, {-1, 0, 0}, 5.0);                                     // beyond d*: not scored
  PlaneScores scores;
  scores.Add(truth, TruePlanes(world, p), u, p, kDStar, kReach);
  const PerceptionErrors e = scores.Errors();
  EXPECT_EQ(e.samples, 3);
  EXPECT_EQ(e.scored_by_ray, 2);  // the third's ray leaves the wall behind
  EXPECT_EQ(e.false_planes, 1);   // its contact is 3 m from the wall
  // Errors sorted: 0 (exact), 2/cos 30 - 2 = 0.3094 (along the tilted ray), 1 (nearest point at
  // 2 m, the plane says 1 m); the angles 0, 30 and 180 deg.
  EXPECT_NEAR(e.distance_max_m, 1.0, 1e-6);
  EXPECT_NEAR(e.distance_p95_m, 1.0, 1e-6);
  EXPECT_NEAR(e.false_plane_max_error_m, 1.0, 1e-6);
  EXPECT_NEAR(e.angle_max_deg, 180.0, 1e-4);

  PlaneScores tilted;
  PerceptionUpdate only;
  AddPlane(&only, 2, p, {-std::cos(tilt), std::sin(tilt), 0}, 2.0);
  only.contacts_I[0] = origin + Eigen::Vector3d(0, -2.0 * std::tan(tilt), 0);  // where the tilted ray meets the face
  tilted.Add(truth, TruePlanes(world, p), only, p, kDStar, kReach);
  EXPECT_NEAR(tilted.Errors().distance_p95_m, 2.0 / std::cos(tilt) - 2.0, 1e-4);
  EXPECT_NEAR(tilted.Errors().angle_p95_deg, 30.0, 1e-4);
  EXPECT_EQ(tilted.Errors().false_planes, 0);
  EXPECT_TRUE(std::isnan(tilted.Errors().false_plane_max_error_m));
}

TEST(PlaneScoring, ScoresEachPlaneAlongItsContactDirectionAndCountsFalsePlanes) {
  ExpectWallScores(Eigen::Vector3d::Zero());
}

TEST(PlaneScoring, GeoreferencedCoordinatesScoreTheSame) {
  ExpectWallScores(Eigen::Vector3d(4.5e6, -2.3e6, -120.0));
}

// One object, two faces: a floor slab (top at z = 0, NED) and a wall (face x = 0) in one mesh.
// Seen from (-2, 0, -1) the object's closest point is on the floor, 1 m below; the wall's plane
// (2 m away) is still scored, exactly, and is not a false plane.
TEST(PlaneScoring, APlaneOfAOnePieceMeshIsScoredWhereItIs) {
  WorldObject floor = MakeBox("floor", At({0, 0, 0.5}), {20, 20, 1});
  const WorldObject wall = MakeBox("wall", At({0.5, 0, -5}), {1, 20, 10});
  const int offset = static_cast<int>(floor.mesh.vertices_I.size());
  for (const Eigen::Vector3d& v : wall.mesh.vertices_I) floor.mesh.vertices_I.push_back(v);
  for (const Eigen::Vector3i& t : wall.mesh.triangles) {
    floor.mesh.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  }
  floor.kind = ObjectKind::kMesh;
  floor.name = "l_shape";
  WorldModel world;
  world.objects.push_back(floor);
  const GroundTruth truth(world);
  const Eigen::Vector3d p(-2, 0, -1);
  PerceptionUpdate u;
  AddPlane(&u, 1, p, {-1, 0, 0}, 2.0);  // the wall
  AddPlane(&u, 2, p, {0, 0, -1}, 1.0);  // the floor
  PlaneScores scores;
  scores.Add(truth, TruePlanes(world, p), u, p, kDStar, kReach);
  const PerceptionErrors e = scores.Errors();
  EXPECT_EQ(e.samples, 2);
  EXPECT_EQ(e.scored_by_ray, 2);
  EXPECT_EQ(e.false_planes, 0);
  EXPECT_LT(e.distance_max_m, 1e-3);
  EXPECT_LT(e.angle_max_deg, 1e-3);
}

// A trunk (radius 0.25 m) seen from 2.5 m, its plane's normal 3 deg off and its contact the foot
// p - d n: the ray toward the contact meets the trunk 0.13 m off its axis, where the surface
// normal is off by asin(2.5 sin 3 deg / 0.25) = 31.6 deg. The plane is scored against the
// trunk's true tangent plane at its closest point (the oracle's): 3 deg, and its true distance.
TEST(PlaneScoring, AThinTrunkIsScoredAgainstItsTangentPlaneNotTheNormalWhereTheRayMeetsIt) {
  WorldModel world;
  world.objects.push_back(MakeCylinder("trunk", At({0, 0, 0}), 0.25, 10.0, 256));
  world.objects.back().id = 0;
  const GroundTruth truth(world);
  const Eigen::Vector3d p(-2.5, 0, 0);
  const double theta = 3.0 * M_PI / 180.0, r = 0.25, h = 2.5 * std::sin(theta);
  PerceptionUpdate u;
  AddPlane(&u, 1, p, {-std::cos(theta), std::sin(theta), 0}, 2.25);
  PlaneScores scores;
  scores.Add(truth, TruePlanes(world, p), u, p, kDStar, kReach);
  const PerceptionErrors e = scores.Errors();
  ASSERT_EQ(e.scored_by_ray, 1);
  ASSERT_EQ(e.scored_by_true_plane, 1);  // the ray met the trunk 0.13 m from its true contact
  EXPECT_NEAR(e.angle_p95_deg, 3.0, 0.05);
  // The plane's distance is the trunk's (2.25 m; inscribed facets are at most
  // r (1 - cos(pi / 256)) = 2e-5 m inside the circle), not the ray's 2.5 cos 3 deg - sqrt(r^2 - h^2).
  EXPECT_LT(e.distance_p95_m, 1e-4);
  EXPECT_GT(2.5 * std::cos(theta) - std::sqrt(r * r - h * h) - 2.25, 0.03);
  EXPECT_EQ(e.false_planes, 0);
}

TEST(PlaneScoring, NoPlaneWithinDStarGivesNoStatisticNotZero) {
  const WorldModel world = Wall(Eigen::Vector3d::Zero());
  const GroundTruth truth(world);
  PerceptionUpdate u;
  AddPlane(&u, 1, {-8, 0, 0}, {-1, 0, 0}, 8.0);
  PlaneScores scores;
  scores.Add(truth, TruePlanes(world, {-8, 0, 0}), u, {-8, 0, 0}, kDStar, kReach);
  const PerceptionErrors e = scores.Errors();
  EXPECT_EQ(e.samples, 0);
  EXPECT_TRUE(std::isnan(e.angle_p95_deg));
  EXPECT_TRUE(std::isnan(e.distance_p95_m));
  EXPECT_TRUE(std::isnan(e.distance_max_m));
}

// Moller-Trumbore over every triangle: the first hit along p + t u, +inf on a miss; *cos_incidence
// is |<u, face normal>| at that hit.
double BruteForceRay(const WorldModel& world, const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                     double* cos_incidence) {
  double best = std::numeric_limits<double>::infinity();
  for (const WorldObject& object : world.objects) {
    const TriangleMesh& m = object.mesh;
    for (const Eigen::Vector3i& tri : m.triangles) {
      const Eigen::Vector3d a = m.vertices_I[tri[0]], e1 = m.vertices_I[tri[1]] - a,
                            e2 = m.vertices_I[tri[2]] - a;
      const Eigen::Vector3d h = u.cross(e2);
      const double det = e1.dot(h);
      if (std::abs(det) < 1e-14) continue;
      const Eigen::Vector3d s = p - a;
      const double bu = s.dot(h) / det;
      if (bu < 0 || bu > 1) continue;
      const Eigen::Vector3d q = s.cross(e1);
      const double bv = u.dot(q) / det;
      if (bv < 0 || bu + bv > 1) continue;
      const double t = e2.dot(q) / det;
      if (t >= 0 && t < best) {
        best = t;
        *cos_incidence = std::abs(u.dot(e1.cross(e2).normalized()));
      }
    }
  }
  return best;
}

TEST(PlaneScoring, TracedRaysAgreeWithBruteForceIntersection) {
  WorldModel world;
  world.objects.push_back(MakeSphere("ball", {0, 0, 0}, 1.5, 2));
  world.objects.push_back(MakeCylinder("post", At({2.5, 1.0, 0}), 0.4, 6.0, 16));
  world.objects.push_back(MakeBox("crate", At({-1.0, 3.0, 0.5}), {1.0, 1.2, 0.8}));
  for (int i = 0; i < 3; ++i) world.objects[i].id = i;
  const GroundTruth truth(world);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-4.0, 4.0);
  int hits = 0, misses = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(uniform(rng), uniform(rng), uniform(rng));
    if (truth.Clearance(p, 0.05).min_clearance < 0.05) continue;  // on or inside an obstacle
    const Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    double cos_incidence = 0.0;
    const double expected = BruteForceRay(world, p, u, &cos_incidence);
    const std::optional<SurfaceHit> hit = TraceRay(truth, p, u, 6.0);
    if (expected <= 6.0 && cos_incidence > 0.2) {
      ASSERT_TRUE(hit.has_value()) << k;
      EXPECT_NEAR(hit->t, expected, 1e-3) << k;
      ++hits;
    } else if (expected > 6.0 + 1e-3) {
      EXPECT_FALSE(hit.has_value()) << k << " t = " << hit->t;
      ++misses;
    }
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(misses, 150);
}

}  // namespace
}  // namespace hoverguard
