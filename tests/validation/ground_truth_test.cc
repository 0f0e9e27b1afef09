// Tests of src/validation/ground_truth.h: distances against closed forms (box in every region,
// triangulated sphere within its facet bound, ground plane, cylinder side and cap), FCL against
// a brute-force loop over every triangle, inside/outside on meshes that repeat vertices, the
// collision boundary at r +- 1 mm, the swept check through a thin wall, the broadphase in a
// 200-box world, bad input, and concurrent queries.

#include "src/validation/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "src/world/generators.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

using Eigen::Isometry3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

WorldModel World(std::vector<WorldObject> objects) {
  WorldModel world;
  world.source = "test";
  for (std::size_t i = 0; i < objects.size(); ++i) objects[i].id = static_cast<int>(i);
  world.objects = std::move(objects);
  return world;
}

Isometry3d Pose(const Vector3d& p, double angle = 0.0, const Vector3d& axis = Vector3d::UnitZ()) {
  Isometry3d pose = Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  pose.translation() = p;
  return pose;
}

Vector3d RandomIn(std::mt19937_64& rng, const Vector3d& lo, const Vector3d& hi) {
  return Vector3d(Uniform(rng, lo.x(), hi.x()), Uniform(rng, lo.y(), hi.y()),
                  Uniform(rng, lo.z(), hi.z()));
}

const ObstacleClearance* Find(const ClearanceResult& result, int id) {
  for (const ObstacleClearance& o : result.obstacles) {
    if (o.object_id == id) return &o;
  }
  return nullptr;
}

// ---- Brute force, independent of the code under test: projection onto the triangle's plane
// when the foot falls inside, else the closest of the three edges.
double SegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double BruteTriangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                             const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a).normalized();
  const Vector3d q = p - n.dot(p - a) * n;
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return std::abs(n.dot(p - a));
  return std::min({SegmentDistance(p, a, b), SegmentDistance(p, b, c), SegmentDistance(p, c, a)});
}

double BruteObjectDistance(const WorldObject& object, const Vector3d& p) {
  double best = kInf;
  const TriangleMesh& m = object.mesh;
  for (const Eigen::Vector3i& t : m.triangles) {
    best = std::min(best, BruteTriangleDistance(p, m.vertices_I[t[0]], m.vertices_I[t[1]],
                                                m.vertices_I[t[2]]));
  }
  return best;
}

// ---- Closed forms.

// A box of half extents h in its frame O: the distance to its surface, the closest point and
// the outward normal, in O.
struct BoxTruth {
  double distance;
  bool inside;
  Vector3d closest_O;
  Vector3d normal_O;
};
BoxTruth BoxClosedForm(const Vector3d& x, const Vector3d& h) {
  BoxTruth out;
  const Vector3d excess = (x.cwiseAbs() - h).cwiseMax(0.0);
  if (excess.norm() > 0) {
    out.inside = false;
    out.closest_O = x.cwiseMax(-h).cwiseMin(h);
    out.distance = (x - out.closest_O).norm();
    out.normal_O = (x - out.closest_O) / out.distance;
    return out;
  }
  out.inside = true;
  int axis = 0;
  (h - x.cwiseAbs()).minCoeff(&axis);
  out.distance = h[axis] - std::abs(x[axis]);
  out.closest_O = x;
  out.closest_O[axis] = std::copysign(h[axis], x[axis]);
  out.normal_O = Vector3d::Zero();
  out.normal_O[axis] = std::copysign(1.0, x[axis]);
  return out;
}

void ExpectMatchesBox(const GroundTruth& truth, const Isometry3d& pose, const Vector3d& h,
                      const Vector3d& x_O, const std::string& label) {
  const Vector3d p = pose * x_O;
  const BoxTruth expected = BoxClosedForm(x_O, h);
  const ClearanceResult result = truth.Clearance(p, kInf);
  ASSERT_EQ(result.obstacles.size(), 1u) << label;
  const ObstacleClearance& o = result.obstacles[0];
  EXPECT_EQ(o.object_id, 0);
  EXPECT_NEAR(o.distance, expected.distance, 1e-12) << label;
  EXPECT_EQ(o.inside, expected.inside) << label;
  EXPECT_NEAR(o.signed_distance, expected.inside ? -expected.distance : expected.distance, 1e-12);
  EXPECT_NEAR((o.closest_point_I - pose * expected.closest_O).norm(), 0.0, 1e-12) << label;
  EXPECT_NEAR((o.normal_I - pose.linear() * expected.normal_O).norm(), 0.0, 1e-9) << label;
  EXPECT_NEAR(result.min_clearance, o.signed_distance, 0.0);
  EXPECT_EQ(result.nearest_object_id, 0);
}

TEST(GroundTruthClearance, PointToBoxMatchesClosedFormInFaceEdgeCornerAndInsideRegions) {
  const Vector3d extents(2, 4, 6), h = extents / 2;
  const Isometry3d pose = Pose({5, -3, -2}, 0.6, Vector3d(1, 2, 3));
  const GroundTruth truth(World({MakeBox("box", pose, extents)}));
  ExpectMatchesBox(truth, pose, h, {1.7, 0.3, -1.1}, "face +x");
  ExpectMatchesBox(truth, pose, h, {0.2, -2.9, 0.4}, "face -y");
  ExpectMatchesBox(truth, pose, h, {1.5, 2.5, 0.3}, "edge +x+y");
  ExpectMatchesBox(truth, pose, h, {-0.4, -2.3, 3.6}, "edge -y+z");
  ExpectMatchesBox(truth, pose, h, {1.2, 2.7, -3.9}, "corner +x+y-z");
  ExpectMatchesBox(truth, pose, h, {-1.01, -2.01, -3.01}, "corner, 1 cm out on each axis");
  ExpectMatchesBox(truth, pose, h, {0.3, 0.2, -0.1}, "inside, nearest face +x");
  ExpectMatchesBox(truth, pose, h, {0.1, 1.6, 2.8}, "inside, nearest face +z");
  ExpectMatchesBox(truth, pose, h, {-0.9, -1.0, 0.5}, "inside, 0.1 m under face -x");
  std::mt19937_64 rng(1);
  for (int i = 0; i < 300; ++i) {
    ExpectMatchesBox(truth, pose, h, RandomIn(rng, -3 * h, 3 * h), "random " + std::to_string(i));
  }
}

TEST(GroundTruthClearance, PointOnAFaceGetsTheFaceNormalAtDistanceZero) {
  const Isometry3d pose = Pose({1, 2, 3}, 0.3, Vector3d(0, 1, 1));
  const GroundTruth truth(World({MakeBox("box", pose, {2, 2, 2})}));
  const Vector3d on_face = pose * Vector3d(1, 0.2, -0.3);  // on +x, up to rounding
  const ClearanceResult result = truth.Clearance(on_face, 1.0);
  ASSERT_EQ(result.obstacles.size(), 1u);
  EXPECT_LT(std::abs(result.obstacles[0].signed_distance), 1e-12);
  EXPECT_NEAR((result.obstacles[0].normal_I - pose.linear() * Vector3d::UnitX()).norm(), 0.0, 1e-12);
}

// MakeSphere's facets are inscribed: the mesh lies inside the sphere and contains the ball of
// radius r_min = min over facets of sqrt(r^2 - rho^2), rho a facet's circumradius (its plane's
// distance from the centre). So a point at D from the centre is at a distance in
// [D - r, D - r_min] outside, and in [r_min - D, r - D] inside when D < r_min.
double CircumradiusMax(const TriangleMesh& mesh) {
  double rho = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d a = mesh.vertices_I[t[0]], b = mesh.vertices_I[t[1]], c = mesh.vertices_I[t[2]];
    const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    rho = std::max(rho, la * lb * lc / (2.0 * (b - a).cross(c - a).norm()));
  }
  return rho;
}

TEST(GroundTruthClearance, PointToTriangulatedSphereIsWithinTheFacetErrorBound) {
  const Vector3d center(10, -4, -6);
  const double r = 2.0;
  const WorldObject sphere = MakeSphere("sphere", center, r, 3);
  const double rho = CircumradiusMax(sphere.mesh);
  const double r_min = std::sqrt(r * r - rho * rho);
  ASSERT_LT(r - r_min, 0.01 * r);  // the bound is tight enough to test anything
  const GroundTruth truth(World({sphere}));
  std::mt19937_64 rng(2);
  const double facet_angle = std::asin(rho / r);
  for (int i = 0; i < 400; ++i) {
    const Vector3d u = RandomIn(rng, Vector3d::Constant(-1), Vector3d::Constant(1)).normalized();
    const bool outside = i % 2 == 0;
    const double D = outside ? Uniform(rng, r + 0.05, r + 4) : Uniform(rng, 0.1, r_min - 0.01);
    const ClearanceResult result = truth.Clearance(center + D * u, kInf);
    ASSERT_EQ(result.obstacles.size(), 1u);
    const ObstacleClearance& o = result.obstacles[0];
    EXPECT_EQ(o.inside, !outside) << "D = " << D;
    if (outside) {
      EXPECT_GE(o.distance, D - r - 1e-12);
      EXPECT_LE(o.distance, D - r_min + 1e-12);
    } else {
      EXPECT_GE(o.distance, r_min - D - 1e-12);
      EXPECT_LE(o.distance, r - D + 1e-12);
    }
    EXPECT_NEAR(o.normal_I.norm(), 1.0, 1e-12);
    // Outside, p = c + d n with c on a facet, edge or vertex, all within the facets' angular
    // circumradius asin(rho / r) of n: so the radial direction of p is too.
    if (outside) {
      EXPECT_GT(o.normal_I.dot(u), std::cos(facet_angle) - 1e-12) << "D = " << D;
    }
  }
}

TEST(GroundTruthClearance, PointToGroundPlaneIsItsHeightAndBelowIsInside) {
  // NED: the ground at depth 3 faces up, -e3; the air is at z < 3.
  const GroundTruth truth(World({MakeGroundPlane("ground", 3.0, 20.0)}));
  const ClearanceResult above = truth.Clearance({1.5, -2, -1.25}, 10.0);
  ASSERT_EQ(above.obstacles.size(), 1u);
  EXPECT_NEAR(above.min_clearance, 4.25, 1e-12);
  EXPECT_FALSE(above.obstacles[0].inside);
  EXPECT_NEAR((above.obstacles[0].closest_point_I - Vector3d(1.5, -2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((above.obstacles[0].normal_I - Vector3d(0, 0, -1)).norm(), 0, 1e-12);

  const ClearanceResult below = truth.Clearance({-4, 7, 3.5}, 10.0);
  ASSERT_EQ(below.obstacles.size(), 1u);
  EXPECT_TRUE(below.obstacles[0].inside);
  EXPECT_NEAR(below.min_clearance, -0.5, 1e-12);
  EXPECT_NEAR((below.obstacles[0].normal_I - Vector3d(0, 0, -1)).norm(), 0, 1e-12);

  const ClearanceResult on = truth.Clearance({2, 2, 3}, 10.0);
  ASSERT_EQ(on.obstacles.size(), 1u);
  EXPECT_EQ(on.min_clearance, 0.0);
  EXPECT_FALSE(on.obstacles[0].inside);
  EXPECT_NEAR((on.obstacles[0].normal_I - Vector3d(0, 0, -1)).norm(), 0, 1e-12);

  // Beyond the square's edge x = 10: the closest point is on the edge.
  const ClearanceResult beyond = truth.Clearance({12, 1, 2}, 10.0);
  ASSERT_EQ(beyond.obstacles.size(), 1u);
  EXPECT_NEAR(beyond.min_clearance, std::hypot(2.0, 1.0), 1e-12);
  EXPECT_NEAR((beyond.obstacles[0].closest_point_I - Vector3d(10, 1, 3)).norm(), 0, 1e-12);

  // Deeper below the ground than the search radius: still reported, as inside.
  const ClearanceResult deep = truth.Clearance({0, 0, 8}, 1.0);
  ASSERT_EQ(deep.obstacles.size(), 1u);
  EXPECT_NEAR(deep.min_clearance, -5.0, 1e-12);
  EXPECT_NEAR(deep.clearance_bound, -5.0, 1e-12);
}

// The inscribed n-gon: a point at radial distance rho is at rho - r in the direction of a rim
// vertex (the closest point is the vertical edge) and at rho - r cos(pi / n) in the direction
// of a facet's middle; in between, within that bracket.
TEST(GroundTruthClearance, PointToCylinderSideAndCapMatchesTheInscribedPolygon) {
  const double r = 0.5, length = 4.0, yaw = 0.37;
  const int n = 32;
  const Isometry3d pose = Pose({1, 2, -3}, yaw);
  const GroundTruth truth(World({MakeCylinder("trunk", pose, r, length, n)}));
  const double rho = 1.5, height = 0.7;
  auto at_angle = [&](double angle) {
    return pose * Vector3d(rho * std::cos(angle), rho * std::sin(angle), height);
  };
  for (int k = 0; k < n; k += 5) {
    const double vertex_angle = 2 * M_PI * k / n;
    const ClearanceResult at_vertex = truth.Clearance(at_angle(vertex_angle), 5.0);
    ASSERT_EQ(at_vertex.obstacles.size(), 1u);
    EXPECT_NEAR(at_vertex.min_clearance, rho - r, 1e-12) << k;
    const double mid_angle = 2 * M_PI * (k + 0.5) / n;
    const ClearanceResult at_mid = truth.Clearance(at_angle(mid_angle), 5.0);
    EXPECT_NEAR(at_mid.min_clearance, rho - r * std::cos(M_PI / n), 1e-12) << k;
    // The facet's normal there is radial.
    const Vector3d radial = pose.linear() * Vector3d(std::cos(mid_angle), std::sin(mid_angle), 0);
    EXPECT_NEAR((at_mid.obstacles[0].normal_I - radial).norm(), 0.0, 1e-12) << k;
  }
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const ClearanceResult result = truth.Clearance(at_angle(Uniform(rng, 0, 2 * M_PI)), 5.0);
    EXPECT_GE(result.min_clearance, rho - r - 1e-12);
    EXPECT_LE(result.min_clearance, rho - r * std::cos(M_PI / n) + 1e-12);
  }
  // Above the top cap (O's +z), over its interior: the height above it, normal along O's z.
  const ClearanceResult above_cap = truth.Clearance(pose * Vector3d(0.1, -0.2, length / 2 + 0.8), 5.0);
  EXPECT_NEAR(above_cap.min_clearance, 0.8, 1e-12);
  EXPECT_NEAR((above_cap.obstacles[0].normal_I - pose.linear() * Vector3d::UnitZ()).norm(), 0, 1e-12);
  // On the axis, inside: the side is closer than either cap.
  const ClearanceResult on_axis = truth.Clearance(pose * Vector3d(0, 0, 0.3), 5.0);
  EXPECT_TRUE(on_axis.obstacles[0].inside);
  EXPECT_NEAR(on_axis.min_clearance, -r * std::cos(M_PI / n), 1e-12);
}

// ---- FCL against the brute force.

std::vector<WorldObject> MixedObjects() {
  std::vector<WorldObject> objects;
  objects.push_back(MakeGroundPlane("ground", 0.0, 40.0));
  objects.push_back(MakeBox("box", Pose({3, 2, -1.5}, 0.4, Vector3d(1, 1, 0)), {2, 1, 3}));
  objects.push_back(MakeBox("slab", Pose({-4, -3, -0.5}, -0.2), {6, 0.3, 1}));
  objects.push_back(MakeCylinder("trunk", Pose({-2, 4, -3}), 0.4, 6.0, 24));
  objects.push_back(MakeCylinder("pipe", Pose({5, -5, -2}, M_PI / 2, Vector3d::UnitX()), 0.3, 5.0, 16));
  objects.push_back(MakeSphere("ball", {0, -1, -4}, 1.2, 2));
  return objects;
}

TEST(GroundTruthClearance, AgreesWithBruteForceOverEveryTriangleOnRandomPoints) {
  const std::vector<WorldObject> objects = MixedObjects();
  const GroundTruth truth(World(objects));
  std::mt19937_64 rng(4);
  int same_nearest = 0;
  for (int i = 0; i < 500; ++i) {
    const Vector3d p = RandomIn(rng, {-8, -8, -7}, {8, 8, 0.5});
    const ClearanceResult result = truth.Clearance(p, kInf);
    ASSERT_EQ(result.obstacles.size(), objects.size());
    std::vector<std::pair<double, int>> brute;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const double d = BruteObjectDistance(objects[k], p);
      brute.emplace_back(d, static_cast<int>(k));
      const ObstacleClearance* o = Find(result, static_cast<int>(k));
      ASSERT_NE(o, nullptr);
      EXPECT_NEAR(o->distance, d, 1e-9) << "object " << k << " point " << p.transpose();
      EXPECT_NEAR((o->closest_point_I - p).norm(), o->distance, 1e-12);
      EXPECT_NEAR(BruteObjectDistance(objects[k], o->closest_point_I), 0.0, 1e-12);  // on the surface
      // The outward normal: p = c + signed_distance * n.
      EXPECT_NEAR((o->closest_point_I + o->signed_distance * o->normal_I - p).norm(), 0.0, 1e-9);
    }
    std::sort(brute.begin(), brute.end());
    // Points under the ground or inside an object have a negative clearance; the nearest by
    // unsigned distance is the nearest by signed distance when no object contains p.
    bool inside_any = false;
    for (const ObstacleClearance& o : result.obstacles) inside_any |= o.inside;
    if (!inside_any && brute[1].first - brute[0].first > 1e-9) {
      EXPECT_EQ(result.nearest_object_id, brute[0].second) << p.transpose();
      EXPECT_NEAR(result.min_clearance, brute[0].first, 1e-9);
      ++same_nearest;
    }
  }
  EXPECT_GT(same_nearest, 300);
}

TEST(GroundTruthClearance, InsideFlagsMatchTheAnalyticSolids) {
  const std::vector<WorldObject> objects = MixedObjects();
  const GroundTruth truth(World(objects));
  std::mt19937_64 rng(5);
  int inside_count = 0;
  for (int i = 0; i < 2000; ++i) {
    // Half the points anywhere, half near one of the boxes (inside and out).
    const WorldObject& near = objects[1 + (i / 2) % 2];
    const Vector3d p = i % 2 == 0 ? RandomIn(rng, {-8, -8, -7}, {8, 8, 0.5})
                                  : near.pose_IO * RandomIn(rng, -0.8 * near.size, 0.8 * near.size);
    const ClearanceResult result = truth.Clearance(p, kInf);
    // Boxes: exact.
    for (int k : {1, 2}) {
      const Vector3d x_O = objects[k].pose_IO.inverse() * p;
      const bool inside = ((x_O.cwiseAbs() - objects[k].size / 2).array() < 0).all();
      EXPECT_EQ(Find(result, k)->inside, inside) << k << ": " << p.transpose();
      inside_count += inside;
    }
    // Ground: below z = 0 within the square.
    EXPECT_EQ(Find(result, 0)->inside, p.z() > 0) << p.transpose();
    // The ball: inside its inscribed radius, outside its radius; the band between is the mesh's.
    const double D = (p - Vector3d(0, -1, -4)).norm();
    const double r_min = std::sqrt(1.2 * 1.2 - std::pow(CircumradiusMax(objects[5].mesh), 2));
    if (D < r_min) {
      EXPECT_TRUE(Find(result, 5)->inside);
    }
    if (D > 1.2) {
      EXPECT_FALSE(Find(result, 5)->inside);
    }
  }
  EXPECT_GT(inside_count, 200);  // (1 / 1.6)^3 of the near points
}

// A mesh that repeats each vertex per face (flat shading) and has sharp edges: a regular
// tetrahedron, normals 109.5 deg apart. Points outside, in an edge's Voronoi region near one
// face's side, have <p - c, n_other face> < 0: the face normal of the wrong one of the two
// triangles sharing the edge would call them inside. Welding plus edge pseudonormals does not.
TEST(GroundTruthClearance, SharpEdgesOfAFlatShadedMeshAreOutsideOnBothSides) {
  const Vector3d v[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const int faces[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  WorldObject tetra;
  tetra.name = "tetra";
  tetra.kind = ObjectKind::kMesh;
  for (const auto& f : faces) {
    const int base = static_cast<int>(tetra.mesh.vertices_I.size());
    for (int k = 0; k < 3; ++k) tetra.mesh.vertices_I.push_back(v[f[k]]);
    tetra.mesh.triangles.emplace_back(base, base + 1, base + 2);
  }
  const GroundTruth truth(World({tetra}));
  auto normal = [&](int f) {
    return (v[faces[f][1]] - v[faces[f][0]]).cross(v[faces[f][2]] - v[faces[f][0]]).normalized();
  };
  int checked = 0;
  for (int f = 0; f < 4; ++f) {
    for (int g = 0; g < 4; ++g) {
      if (f == g) continue;
      // The edge shared by faces f and g: the two vertices they have in common.
      std::vector<int> common;
      for (int a : faces[f]) {
        for (int b : faces[g]) {
          if (a == b) common.push_back(a);
        }
      }
      ASSERT_EQ(common.size(), 2u);
      const Vector3d mid = 0.5 * (v[common[0]] + v[common[1]]);
      const Vector3d away = 0.1 * normal(f) + 1.0 * normal(g);  // near g's side of the region
      ASSERT_LT(away.dot(normal(f)), 0.0);
      const Vector3d p = mid + 0.05 * away;
      const ClearanceResult result = truth.Clearance(p, 1.0);
      ASSERT_EQ(result.obstacles.size(), 1u);
      EXPECT_FALSE(result.obstacles[0].inside) << "faces " << f << ", " << g;
      EXPECT_NEAR(result.obstacles[0].distance, 0.05 * away.norm(), 1e-12);
      // Just inside the same edge.
      const ClearanceResult in = truth.Clearance(mid - 0.01 * (normal(f) + normal(g)), 1.0);
      EXPECT_TRUE(in.obstacles[0].inside) << "faces " << f << ", " << g;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
  // Corners: outside along the vertex's direction, inside toward the centroid.
  for (const Vector3d& corner : v) {
    EXPECT_FALSE(truth.Clearance(1.05 * corner, 1.0).obstacles[0].inside);
    EXPECT_TRUE(truth.Clearance(0.95 * corner, 1.0).obstacles[0].inside);
  }
}

TEST(GroundTruthClearance, RadiusLimitsTheReportToObjectsCloserThanIt) {
  const std::vector<WorldObject> objects = MixedObjects();
  const GroundTruth truth(World(objects));
  std::mt19937_64 rng(6);
  for (int i = 0; i < 200; ++i) {
    const Vector3d p = RandomIn(rng, {-8, -8, -7}, {8, 8, -0.1});
    const double radius = Uniform(rng, 0.2, 4.0);
    const ClearanceResult result = truth.Clearance(p, radius);
    const ClearanceResult all = truth.Clearance(p, kInf);
    std::vector<int> expected;
    for (const ObstacleClearance& o : all.obstacles) {
      if (o.distance < radius || o.inside) expected.push_back(o.object_id);
    }
    std::vector<int> got;
    for (const ObstacleClearance& o : result.obstacles) got.push_back(o.object_id);
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected) << p.transpose() << " radius " << radius;
    EXPECT_NEAR(result.clearance_bound, std::min(all.min_clearance, radius), 1e-15);
    if (expected.empty()) {
      EXPECT_EQ(result.min_clearance, kInf);
      EXPECT_EQ(result.nearest_object_id, -1);
    }
  }
}

// 200 unit cubes on a 20 x 10 grid, 5 m apart: a query touches only the cubes whose bounds
// reach the query box, and reports exactly the cubes closer than the radius.
TEST(GroundTruthClearance, ManyObjectWorldTouchesOnlyNearbyObjects) {
  std::vector<WorldObject> objects;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 10; ++j) {
      objects.push_back(MakeBox("cube", Pose({5.0 * i, 5.0 * j, -0.5}), {1, 1, 1}));
    }
  }
  const GroundTruth truth(World(objects));
  EXPECT_EQ(truth.ObjectCount(), 200);
  EXPECT_EQ(truth.TriangleCount(), 200u * 12u);
  std::mt19937_64 rng(8);
  const double radius = 3.0;
  int max_tested = 0;
  for (int q = 0; q < 300; ++q) {
    const Vector3d p = RandomIn(rng, {-2, -2, -3}, {97, 47, 1});
    const ClearanceResult result = truth.Clearance(p, radius);
    int reach = 0;  // cubes whose (padded) bounds overlap the query cube
    std::vector<int> closer;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const Vector3d x = p - objects[k].pose_IO.translation();
      if ((x.cwiseAbs().array() <= radius + 0.5 + 1e-6).all()) ++reach;
      const BoxTruth exact = BoxClosedForm(x, Vector3d::Constant(0.5));
      if (exact.distance < radius || exact.inside) closer.push_back(static_cast<int>(k));
    }
    EXPECT_EQ(result.candidates_tested, reach) << p.transpose();
    max_tested = std::max(max_tested, result.candidates_tested);
    std::vector<int> got;
    for (const ObstacleClearance& o : result.obstacles) got.push_back(o.object_id);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, closer) << p.transpose();
    for (const ObstacleClearance& o : result.obstacles) {
      const BoxTruth exact =
          BoxClosedForm(p - objects[o.object_id].pose_IO.translation(), Vector3d::Constant(0.5));
      EXPECT_NEAR(o.distance, exact.distance, 1e-12);
    }
  }
  EXPECT_LE(max_tested, 4);  // out of 200
}

// NearestClearance (the collision monitor's query) is Clearance's front, to the bit: on the mixed
// objects (inside points included: under the ground, in the boxes) and on a field of cubes, at a
// finite radius and the whole world's.
void ExpectNearestIsClearanceFront(const GroundTruth& truth, const Vector3d& p, double radius) {
  const ClearanceResult all = truth.Clearance(p, radius);
  const ClearanceResult nearest = truth.NearestClearance(p, radius);
  EXPECT_EQ(nearest.nearest_object_id, all.nearest_object_id) << p.transpose();
  EXPECT_EQ(std::memcmp(&nearest.min_clearance, &all.min_clearance, sizeof(double)), 0) << p.transpose();
  EXPECT_EQ(std::memcmp(&nearest.clearance_bound, &all.clearance_bound, sizeof(double)), 0)
      << p.transpose();
  ASSERT_EQ(nearest.obstacles.size(), all.obstacles.empty() ? 0u : 1u);
  if (!all.obstacles.empty()) {
    const ObstacleClearance& a = all.obstacles.front();
    const ObstacleClearance& b = nearest.obstacles.front();
    EXPECT_EQ(b.triangle, a.triangle);
    EXPECT_EQ(b.inside, a.inside);
    EXPECT_TRUE(b.closest_point_I == a.closest_point_I) << p.transpose();
    EXPECT_TRUE(b.normal_I == a.normal_I) << p.transpose();
  }
  EXPECT_EQ(nearest.candidates_tested, all.candidates_tested);
}

// With classes (here: odd and even object ids), each class's nearest is Clearance's first object
// of that class, to the bit, the two by increasing distance.
void ExpectNearestPerClassIsClearancesFirstOfEach(const GroundTruth& truth, const Vector3d& p,
                                                  double radius, const std::vector<char>& odd) {
  const ClearanceResult all = truth.Clearance(p, radius);
  const ClearanceResult per_class = truth.NearestClearance(p, radius, &odd);
  std::vector<const ObstacleClearance*> expected;
  bool seen[2] = {false, false};
  for (const ObstacleClearance& o : all.obstacles) {
    const int c = odd.at(static_cast<std::size_t>(o.object_id));
    if (!seen[c]) expected.push_back(&o);
    seen[c] = true;
  }
  ASSERT_EQ(per_class.obstacles.size(), expected.size()) << p.transpose();
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const ObstacleClearance& a = *expected[k];
    const ObstacleClearance& b = per_class.obstacles[k];
    EXPECT_EQ(b.object_id, a.object_id) << p.transpose();
    EXPECT_EQ(std::memcmp(&b.signed_distance, &a.signed_distance, sizeof(double)), 0) << p.transpose();
    EXPECT_EQ(b.triangle, a.triangle);
    EXPECT_EQ(b.inside, a.inside);
    EXPECT_TRUE(b.closest_point_I == a.closest_point_I) << p.transpose();
  }
  EXPECT_EQ(per_class.nearest_object_id, all.nearest_object_id);
  EXPECT_EQ(std::memcmp(&per_class.min_clearance, &all.min_clearance, sizeof(double)), 0);
}

TEST(GroundTruthNearestClearance, IsClearancesFrontBitForBit) {
  const std::vector<WorldObject> objects = MixedObjects();
  const GroundTruth truth(World(objects));
  std::vector<char> odd;
  for (std::size_t i = 0; i < objects.size(); ++i) odd.push_back(static_cast<char>(i % 2));
  std::mt19937_64 rng(11);
  int inside = 0, found = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d p = RandomIn(rng, {-8, -8, -7}, {8, 8, 0.5});
    for (const double radius : {0.5, 3.0, kInf}) {
      ExpectNearestIsClearanceFront(truth, p, radius);
      ExpectNearestPerClassIsClearancesFirstOfEach(truth, p, radius, odd);
      const ClearanceResult r = truth.Clearance(p, radius);
      inside += !r.obstacles.empty() && r.obstacles.front().inside;
      found += !r.obstacles.empty();
    }
  }
  EXPECT_GT(inside, 400);  // 489: the test reaches the inside branches
  EXPECT_GT(found, 3000);

  std::vector<WorldObject> cubes;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) cubes.push_back(MakeBox("cube", Pose({1.5 * i, 1.5 * j, -0.5}), {1, 1, 1}));
  }
  const GroundTruth field(World(cubes));
  for (int i = 0; i < 2000; ++i) {
    const Vector3d p = RandomIn(rng, {-2, -2, -2}, {16, 16, 1});
    ExpectNearestIsClearanceFront(field, p, 2.0);
  }
}

// ---- Collisions.

// A 5 cm wall, 20 m wide, its -x face at x = 4.975.
WorldObject Wall(double x_center = 5.0, double thickness = 0.05) {
  return MakeBox("wall", Pose({x_center, 0, -5}), {thickness, 20, 20});
}

TEST(GroundTruthCollide, SphereCollidesOnlyWhenCloserThanItsRadius) {
  const GroundTruth truth(World({MakeGroundPlane("ground", 0, 100), Wall()}));
  const double face = 4.975, r = 0.5;
  const VehicleShape sphere = VehicleShape::Sphere(r);
  const Quaterniond q(Eigen::AngleAxisd(0.7, Vector3d(1, -1, 2).normalized()));
  const CollisionCheck clear = truth.Collide(sphere, {face - r - 1e-3, 0.3, -5}, q);
  EXPECT_FALSE(clear.collides);
  EXPECT_TRUE(clear.contacts.empty());
  EXPECT_EQ(clear.FirstObjectId(), -1);
  const CollisionCheck touching = truth.Collide(sphere, {face - r + 1e-3, 0.3, -5}, q);
  ASSERT_TRUE(touching.collides);
  ASSERT_EQ(touching.contacts.size(), 1u);
  EXPECT_EQ(touching.FirstObjectId(), 1);
  EXPECT_FALSE(touching.contacts[0].shape_inside);
  // The contact point is in the lens where sphere and wall overlap (world frame).
  const Vector3d c = touching.contacts[0].point_I;
  EXPECT_GE(c.x(), face - 1e-3 - 1e-9);
  EXPECT_LE(c.x(), face + 1e-9);
  EXPECT_LE(std::hypot(c.y() - 0.3, c.z() + 5), std::sqrt(r * r - (r - 1e-3) * (r - 1e-3)) + 1e-9);
  // The ground, r +- 1 mm below the centre (NED: the ground at z = 0, the vehicle at z < 0).
  EXPECT_FALSE(truth.Collide(sphere, {0, 0, -r - 1e-3}, q).collides);
  const CollisionCheck on_ground = truth.Collide(sphere, {0, 0, -r + 1e-3}, q);
  ASSERT_TRUE(on_ground.collides);
  EXPECT_EQ(on_ground.FirstObjectId(), 0);
}

TEST(GroundTruthCollide, CapsuleAxisIsTheChosenBodyAxisRotatedByTheAttitude) {
  const GroundTruth truth(World({Wall()}));
  const double face = 4.975, r = 0.2, length = 1.0;
  const double reach = 0.5 * length + r;  // centre to tip along the axis
  const VehicleShape along_x = VehicleShape::Capsule(r, length, BodyAxis::kX);
  const VehicleShape along_z = VehicleShape::Capsule(r, length, BodyAxis::kZ);
  const Quaterniond level = Quaterniond::Identity();
  EXPECT_FALSE(truth.Collide(along_x, {face - reach - 1e-3, 0, -5}, level).collides);
  const CollisionCheck tip = truth.Collide(along_x, {face - reach + 1e-3, 0, -5}, level);
  ASSERT_TRUE(tip.collides);
  EXPECT_EQ(tip.FirstObjectId(), 0);
  EXPECT_GE(tip.contacts[0].point_I.x(), face - 1e-3 - 1e-6);
  EXPECT_LE(tip.contacts[0].point_I.x(), face + 1e-6);
  // Along body z, the same position reaches only r toward the wall.
  EXPECT_FALSE(truth.Collide(along_z, {face - reach + 1e-3, 0, -5}, level).collides);
  EXPECT_FALSE(truth.Collide(along_z, {face - r - 1e-3, 0, -5}, level).collides);
  EXPECT_TRUE(truth.Collide(along_z, {face - r + 1e-3, 0, -5}, level).collides);
  // Pitched so that body z points along world x (a +90 deg turn about y), it reaches as far.
  const Quaterniond z_to_x(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()));
  EXPECT_FALSE(truth.Collide(along_z, {face - reach - 1e-3, 0, -5}, z_to_x).collides);
  EXPECT_TRUE(truth.Collide(along_z, {face - reach + 1e-3, 0, -5}, z_to_x).collides);
  // And body x, yawed 90 deg, lies along world y: clear at the same spot.
  const Quaterniond yawed(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  EXPECT_FALSE(truth.Collide(along_x, {face - reach + 1e-3, 0, -5}, yawed).collides);
}

TEST(GroundTruthCollide, ShapeEntirelyInsideAnObstacleCollides) {
  // FCL tests surfaces only: a sphere inside a box touches no triangle.
  const GroundTruth truth(World({MakeBox("block", Pose({0, 0, -2}), {4, 4, 4}),
                                 MakeGroundPlane("ground", 0, 50)}));
  const CollisionCheck inside = truth.Collide(VehicleShape::Sphere(0.3), {0.5, -0.2, -2.1},
                                              Quaterniond::Identity());
  ASSERT_TRUE(inside.collides);
  ASSERT_EQ(inside.contacts.size(), 1u);
  EXPECT_EQ(inside.FirstObjectId(), 0);
  EXPECT_TRUE(inside.contacts[0].shape_inside);
  EXPECT_NEAR((inside.contacts[0].point_I - Vector3d(0.5, -0.2, -2.1)).norm(), 0, 0);
  // Far under the ground, clear of its sheet.
  const CollisionCheck buried = truth.Collide(VehicleShape::Capsule(0.2, 0.5, BodyAxis::kX),
                                              {10, 10, 3}, Quaterniond::Identity());
  ASSERT_TRUE(buried.collides);
  EXPECT_EQ(buried.FirstObjectId(), 1);
  EXPECT_TRUE(buried.contacts[0].shape_inside);
}

TEST(GroundTruthCollide, ReportsEveryCollidingObjectByIncreasingId) {
  // Two boxes 0.4 m apart; a sphere of radius 0.3 between them reaches both.
  const GroundTruth truth(World({MakeBox("far", Pose({0, 10, -1}), {1, 1, 1}),
                                 MakeBox("right", Pose({0.7, 0, -1}), {1, 1, 1}),
                                 MakeBox("left", Pose({-0.7, 0, -1}), {1, 1, 1})}));
  const CollisionCheck both = truth.Collide(VehicleShape::Sphere(0.3), {0, 0, -1}, Quaterniond::Identity());
  ASSERT_EQ(both.contacts.size(), 2u);
  EXPECT_EQ(both.contacts[0].object_id, 1);
  EXPECT_EQ(both.contacts[1].object_id, 2);
  EXPECT_EQ(both.candidates_tested, 2);  // "far" is never looked at
}

TEST(GroundTruthSweptCollide, ThinWallCrossedInOneStepIsCaughtWhileBothEndsMissIt) {
  // 5 cm wall centred at x = 0; a 10 cm sphere jumps from x = -0.2 to x = +0.2 in one step.
  const GroundTruth truth(World({Wall(0.0, 0.05), MakeGroundPlane("ground", 0, 100)}));
  const VehicleShape shape = VehicleShape::Sphere(0.1);
  const Vector3d p0(-0.2, 1, -5), p1(0.2, 1.1, -5);
  EXPECT_FALSE(truth.Collide(shape, p0, Quaterniond::Identity()).collides);
  EXPECT_FALSE(truth.Collide(shape, p1, Quaterniond::Identity()).collides);
  const CollisionCheck swept = truth.SweptCollide(shape, p0, p1);
  ASSERT_TRUE(swept.collides);
  ASSERT_EQ(swept.contacts.size(), 1u);
  EXPECT_EQ(swept.FirstObjectId(), 0);
  // The contact is in the wall's slab and within the capsule.
  const Vector3d c = swept.contacts[0].point_I;
  EXPECT_LE(std::abs(c.x()), 0.025 + 1e-6);
  EXPECT_LE(SegmentDistance(c, p0, p1), 0.1 + 1e-6);
}

TEST(GroundTruthSweptCollide, SphereSweptPastObstaclesIsExactAtItsRadiusPlusMinusAMillimetre) {
  // A trunk of 32 facets yawed so that a facet's middle faces -x: its plane is x = -a.
  const int n = 32;
  const double a = 0.5 * std::cos(M_PI / n);
  const GroundTruth truth(World({Wall(), MakeCylinder("trunk", Pose({0, 0, -5}, -M_PI / n), 0.5, 4, n)}));
  const double face = 4.975, r = 0.3;
  const VehicleShape shape = VehicleShape::Sphere(r);
  // Along the wall, parallel to it.
  EXPECT_FALSE(truth.SweptCollide(shape, {face - r - 1e-3, -2, -5}, {face - r - 1e-3, 2, -4}).collides);
  const CollisionCheck grazing = truth.SweptCollide(shape, {face - r + 1e-3, -2, -5}, {face - r + 1e-3, 2, -4});
  ASSERT_TRUE(grazing.collides);
  EXPECT_EQ(grazing.FirstObjectId(), 0);
  // Past the trunk: the closest approach is mid-step, the ends are 3 m away.
  for (double sign : {-1.0, 1.0}) {
    const double x = -a - r + sign * 1e-3;
    const Vector3d p0(x, -3, -5), p1(x, 3, -5);
    EXPECT_FALSE(truth.Collide(shape, p0, Quaterniond::Identity()).collides);
    EXPECT_FALSE(truth.Collide(shape, p1, Quaterniond::Identity()).collides);
    const CollisionCheck swept = truth.SweptCollide(shape, p0, p1);
    EXPECT_EQ(swept.collides, sign > 0) << "x = " << x;
    if (swept.collides) {
      EXPECT_EQ(swept.FirstObjectId(), 1);
    }
  }
}

TEST(GroundTruthSweptCollide, ZeroStepIsTheBoundingSphereAndCapsulesSweepTheirBoundingRadius) {
  const GroundTruth truth(World({Wall()}));
  const double face = 4.975;
  const VehicleShape capsule = VehicleShape::Capsule(0.1, 0.4, BodyAxis::kZ);  // bounding 0.3
  const Vector3d near(face - 0.25, 0, -5), far(face - 0.35, 0, -5);
  // Level, the capsule (axis vertical) reaches 0.1 toward the wall: no contact at 0.25.
  EXPECT_FALSE(truth.Collide(capsule, near, Quaterniond::Identity()).collides);
  // The swept check does not know the attitude during the step: it uses the bounding radius.
  EXPECT_TRUE(truth.SweptCollide(capsule, near, near).collides);
  EXPECT_FALSE(truth.SweptCollide(capsule, far, far).collides);
  EXPECT_TRUE(truth.SweptCollide(capsule, far, near).collides);
}

// ---- Bad input and set-up.

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(GroundTruth, RefusesBadQueriesNamingTheArgument) {
  const GroundTruth truth(World({Wall()}));
  EXPECT_EQ(Message([&] { truth.Clearance({0, 0, 0}, 0.0); }), "radius = 0: must be > 0");
  EXPECT_EQ(Message([&] { truth.Clearance({0, 0, 0}, -1.0); }), "radius = -1: must be > 0");
  EXPECT_EQ(Message([&] { truth.Clearance({0, 0, 0}, NAN); }), "radius = nan: must be > 0");
  EXPECT_EQ(Message([&] { truth.Clearance({0, NAN, 0}, 1.0); }), "p_I = (0, nan, 0): must be finite");
  EXPECT_EQ(Message([&] { truth.Collide(VehicleShape::Sphere(-0.1), {0, 0, 0}, Quaterniond::Identity()); }),
            "vehicle_shape.radius = -0.1: must be finite and > 0");
  EXPECT_EQ(Message([&] {
              truth.Collide(VehicleShape::Capsule(0.1, -2, BodyAxis::kX), {0, 0, 0}, Quaterniond::Identity());
            }),
            "vehicle_shape.length = -2: must be finite and >= 0");
  EXPECT_EQ(Message([&] { truth.Collide(VehicleShape{}, {0, 0, 0}, Quaterniond(0, 0, 0, 0)); }),
            "q_IB = (0, 0, 0, 0): must be finite and non-zero");
  EXPECT_EQ(Message([&] { truth.SweptCollide(VehicleShape{}, {0, 0, 0}, {INFINITY, 0, 0}); }),
            "p1_I = (inf, 0, 0): must be finite");
}

TEST(GroundTruth, RefusesBrokenMeshesNamingTheTriangleOrVertex) {
  WorldObject broken;
  broken.mesh.vertices_I = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  broken.mesh.triangles = {{0, 1, 2}, {0, 1, 7}};
  EXPECT_EQ(Message([&] { GroundTruth truth(World({Wall(), broken})); }),
            "world.objects[1].mesh.triangles[1] = (0, 1, 7): vertex index out of range [0, 3)");
  WorldObject nan_vertex;
  nan_vertex.mesh.vertices_I = {{0, 0, 0}, {1, NAN, 0}, {0, 1, 0}};
  nan_vertex.mesh.triangles = {{0, 1, 2}};
  EXPECT_EQ(Message([&] { GroundTruth truth(World({nan_vertex})); }),
            "world.objects[0].mesh.vertices_I[1] = (1, nan, 0): must be finite");
}

TEST(GroundTruth, DropsDegenerateTrianglesAndReportsTheOriginalTriangleIndex) {
  WorldObject sheet;
  sheet.kind = ObjectKind::kMesh;
  sheet.mesh.vertices_I = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  sheet.mesh.triangles = {{0, 1, 2}, {0, 0, 3}, {0, 1, 3}};  // collinear, repeated index, good
  WorldObject empty;  // no triangles at all: kept, never reported
  const GroundTruth truth(World({empty, sheet}));
  EXPECT_EQ(truth.ObjectCount(), 2);
  EXPECT_EQ(truth.TriangleCount(), 1u);
  // The good triangle's normal is +z (down, NED): the point below it is outside.
  const ClearanceResult result = truth.Clearance({0.2, 0.2, 1}, kInf);
  ASSERT_EQ(result.obstacles.size(), 1u);
  EXPECT_EQ(result.obstacles[0].object_id, 1);
  EXPECT_EQ(result.obstacles[0].triangle, 2);
  EXPECT_NEAR(result.min_clearance, 1.0, 1e-15);
}

TEST(GroundTruth, EmptyWorldHasNothingToReport) {
  const GroundTruth truth(World({}));
  const ClearanceResult result = truth.Clearance({0, 0, 0}, 5.0);
  EXPECT_TRUE(result.obstacles.empty());
  EXPECT_EQ(result.min_clearance, kInf);
  EXPECT_EQ(result.clearance_bound, 5.0);
  EXPECT_FALSE(truth.Collide(VehicleShape{}, {0, 0, 0}, Quaterniond::Identity()).collides);
  EXPECT_FALSE(truth.SweptCollide(VehicleShape{}, {0, 0, 0}, {1, 0, 0}).collides);
}

// Queries are const and share the BVHs and the broadphase: four threads at once give the same
// answers, bit for bit, as one thread.
TEST(GroundTruth, ConcurrentQueriesGiveTheSerialAnswers) {
  const GroundTruth truth(World(MixedObjects()));
  std::mt19937_64 rng(9);
  std::vector<Vector3d> points;
  for (int i = 0; i < 400; ++i) points.push_back(RandomIn(rng, {-8, -8, -7}, {8, 8, 0.5}));
  const VehicleShape capsule = VehicleShape::Capsule(0.3, 0.6, BodyAxis::kX);
  const Quaterniond q(Eigen::AngleAxisd(0.4, Vector3d(0, 1, 1).normalized()));
  struct Answer {
    double clearance;
    int nearest;
    bool collides;
    bool swept;
  };
  auto answer = [&](const Vector3d& p) {
    const ClearanceResult c = truth.Clearance(p, 3.0);
    return Answer{c.min_clearance, c.nearest_object_id, truth.Collide(capsule, p, q).collides,
                  truth.SweptCollide(capsule, p, p + Vector3d(0.5, 0.2, 0)).collides};
  };
  std::vector<Answer> serial;
  for (const Vector3d& p : points) serial.push_back(answer(p));
  std::vector<std::vector<Answer>> parallel(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 3; ++rep) {
        for (std::size_t i = t; i < points.size(); i += 2) parallel[t].push_back(answer(points[i]));
      }
    });
  }
  for (std::thread& th : threads) th.join();
  int collisions = 0;
  for (int t = 0; t < 4; ++t) {
    std::size_t k = 0;
    for (int rep = 0; rep < 3; ++rep) {
      for (std::size_t i = t; i < points.size(); i += 2, ++k) {
        EXPECT_EQ(parallel[t][k].clearance, serial[i].clearance);
        EXPECT_EQ(parallel[t][k].nearest, serial[i].nearest);
        EXPECT_EQ(parallel[t][k].collides, serial[i].collides);
        EXPECT_EQ(parallel[t][k].swept, serial[i].swept);
        collisions += serial[i].collides;
      }
    }
  }
  EXPECT_GT(collisions, 0);
}

}  // namespace
}  // namespace hoverguard
