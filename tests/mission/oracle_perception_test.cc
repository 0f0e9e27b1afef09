#include "src/mission/oracle_perception.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/validation/point_triangle.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;


// A quad (a, b, c, d in order) as an n x m grid of cells, two triangles each, wound a b c.
void AddQuad(TriangleMesh* mesh, const Vector3d& a, const Vector3d& b, const Vector3d& c,
             const Vector3d& d, int n = 1, int m = 1) {
  const int base = static_cast<int>(mesh->vertices_I.size());
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= m; ++j) {
      const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / m;
      mesh->vertices_I.push_back((1 - u) * (1 - v) * a + u * (1 - v) * b + u * v * c + (1 - u) * v * d);
    }
  }
  const auto at = [&](int i, int j) { return base + i * (m + 1) + j; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      mesh->triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      mesh->triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
}

// An axis-aligned box [lo, hi] (closed, wound outward seen from outside: either way the oracle
// does not care), each face an n x n grid.
void AddBox(TriangleMesh* mesh, const Vector3d& lo, const Vector3d& hi, int n = 1) {
  const Vector3d p000 = lo, p111 = hi;
  const Vector3d p100(hi.x(), lo.y(), lo.z()), p010(lo.x(), hi.y(), lo.z()), p001(lo.x(), lo.y(), hi.z());
  const Vector3d p110(hi.x(), hi.y(), lo.z()), p101(hi.x(), lo.y(), hi.z()), p011(lo.x(), hi.y(), hi.z());
  AddQuad(mesh, p000, p010, p110, p100, n, n);
  AddQuad(mesh, p001, p101, p111, p011, n, n);
  AddQuad(mesh, p000, p100, p101, p001, n, n);
  AddQuad(mesh, p010, p011, p111, p110, n, n);
  AddQuad(mesh, p000, p001, p011, p010, n, n);
  AddQuad(mesh, p100, p110, p111, p101, n, n);
}

WorldObject Object(int id, const TriangleMesh& mesh) {
  WorldObject object;
  object.id = id;
  object.name = "object/" + std::to_string(id);
  object.mesh = mesh;
  return object;
}

WorldModel OneObject(const TriangleMesh& mesh) {
  WorldModel world;
  world.objects.push_back(Object(0, mesh));
  return world;
}

// The brute-force distance from p to the triangles of one patch.
double PatchDistance(const WorldModel& world, const OraclePerception& oracle, int patch,
                     const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const WorldObject& object : world.objects) {
    for (std::size_t k = 0; k < object.mesh.triangles.size(); ++k) {
      if (oracle.PatchOf(object.id, static_cast<int>(k)) != patch) continue;
      const Eigen::Vector3i& t = object.mesh.triangles[k];
      const TriangleClosestPoint c = ClosestPointOnTriangle(
          p, object.mesh.vertices_I[t[0]], object.mesh.vertices_I[t[1]], object.mesh.vertices_I[t[2]]);
      best = std::min(best, std::sqrt(c.squared_distance));
    }
  }
  return best;
}

// Every plane's d is the brute-force distance to its patch, and its normal points from the
// contact to p.
void ExpectTrueDistances(const WorldModel& world, const OraclePerception& oracle,
                         const PerceptionUpdate& update, const Vector3d& p) {
  ASSERT_EQ(update.planes.size(), oracle.last_patches().size());
  for (std::size_t i = 0; i < update.planes.size(); ++i) {
    const Plane& plane = update.planes[i];
    EXPECT_NEAR(plane.Distance(p), PatchDistance(world, oracle, oracle.last_patches()[i], p),
                1e-9 * (1 + p.norm()));
    EXPECT_NEAR((p - update.contacts_I[i]).normalized().dot(plane.n_I), 1.0, 1e-12);
  }
}

// The plane of `update` with normal within 1e-9 of n, or nullptr.
const Plane* Find(const PerceptionUpdate& update, const Vector3d& n) {
  for (const Plane& plane : update.planes) {
    if ((plane.n_I - n).norm() < 1e-9) return &plane;
  }
  return nullptr;
}

TEST(OraclePerception, OnePieceRoomGivesOnePlanePerWallWithinRange) {
  // Room x in [-5, 5], y in [-4, 4], floor z = 0, ceiling z = -3 (NED), one mesh, each wall a
  // 4 x 4 grid of quads.
  TriangleMesh mesh;
  AddBox(&mesh, Vector3d(-5, -4, -3), Vector3d(5, 4, 0), 4);
  const WorldModel world = OneObject(mesh);
  OraclePerception oracle(world, 6.5);
  EXPECT_EQ(oracle.PatchCount(), 6);
  const Vector3d p(2, 1, -1.2);
  const PerceptionUpdate update = oracle.Update(0.0, p);
  // East x = 5 (3 m), north y = 4 (3 m), south y = -4 (5 m), floor (1.2 m), ceiling (1.8 m); the
  // west wall is 7 m away, beyond the range.
  ASSERT_EQ(update.planes.size(), 5u);
  const std::vector<std::pair<Vector3d, double>> expected = {
      {Vector3d(-1, 0, 0), 3.0}, {Vector3d(0, -1, 0), 3.0}, {Vector3d(0, 1, 0), 5.0},
      {Vector3d(0, 0, -1), 1.2}, {Vector3d(0, 0, 1), 1.8}};
  for (const auto& [n, d] : expected) {
    const Plane* plane = Find(update, n);
    ASSERT_NE(plane, nullptr) << n.transpose();
    EXPECT_NEAR(plane->Distance(p), d, 1e-12);
  }
  ExpectTrueDistances(world, oracle, update, p);
}

TEST(OraclePerception, TerrainRingDoesNotHideTheWallsOfAOnePieceBuilding) {
  // A 10 x 10 x 6 m building and the terrain round it out to 20 m, one mesh.
  TriangleMesh mesh;
  AddBox(&mesh, Vector3d(-5, -5, -6), Vector3d(5, 5, 0), 2);
  AddQuad(&mesh, Vector3d(5, -20, 0), Vector3d(20, -20, 0), Vector3d(20, 20, 0), Vector3d(5, 20, 0), 3, 8);
  AddQuad(&mesh, Vector3d(-20, -20, 0), Vector3d(-5, -20, 0), Vector3d(-5, 20, 0), Vector3d(-20, 20, 0), 3, 8);
  AddQuad(&mesh, Vector3d(-5, 5, 0), Vector3d(5, 5, 0), Vector3d(5, 20, 0), Vector3d(-5, 20, 0), 2, 3);
  AddQuad(&mesh, Vector3d(-5, -20, 0), Vector3d(5, -20, 0), Vector3d(5, -5, 0), Vector3d(-5, -5, 0), 2, 3);
  const WorldModel world = OneObject(mesh);
  OraclePerception oracle(world, 6.5);
  const Vector3d p(7, 0.5, -1);  // 1 m above the terrain, 2 m from the east wall
  const PerceptionUpdate update = oracle.Update(0.0, p);
  ASSERT_EQ(update.planes.size(), 2u);
  const Plane* ground = Find(update, Vector3d(0, 0, -1));
  const Plane* wall = Find(update, Vector3d(1, 0, 0));
  ASSERT_NE(ground, nullptr);
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(ground->Distance(p), 1.0, 1e-12);
  EXPECT_NEAR(wall->Distance(p), 2.0, 1e-12);
  ExpectTrueDistances(world, oracle, update, p);
}

TEST(OraclePerception, WallSplitIntoFiftyCoplanarPiecesIsOnePlaneWithAStableId) {
  // The wall x = 0, y in [-25, 25], z in [-4, 0], as 50 objects of 1 m each (split: node).
  WorldModel world;
  for (int k = 0; k < 50; ++k) {
    TriangleMesh piece;
    AddQuad(&piece, Vector3d(0, -25 + k, -4), Vector3d(0, -24 + k, -4), Vector3d(0, -24 + k, 0),
            Vector3d(0, -25 + k, 0));
    world.objects.push_back(Object(k, piece));
  }
  OraclePerception oracle(world, 6.5);
  int id = -1;
  for (double y = -20.0; y <= 20.0; y += 0.4) {  // along the wall, across patch cells
    const Vector3d p(2, y + 0.05, -2);
    const PerceptionUpdate update = oracle.Update(0.0, p);
    ASSERT_EQ(update.planes.size(), 1u) << "y = " << y;
    EXPECT_LT((update.planes[0].n_I - Vector3d::UnitX()).norm(), 1e-12);
    EXPECT_NEAR(update.planes[0].Distance(p), 2.0, 1e-12);
    if (id < 0) id = update.planes[0].id;
    EXPECT_EQ(update.planes[0].id, id) << "y = " << y;
    ExpectTrueDistances(world, oracle, update, p);
  }
}

TEST(OraclePerception, ThirtyTwoFacetTrunkIsOnePlaneWithAStableId) {
  constexpr int kFacets = 32;
  const double radius = 0.3;
  TriangleMesh mesh;
  for (int k = 0; k < kFacets; ++k) {
    const double a0 = 2 * M_PI * k / kFacets, a1 = 2 * M_PI * (k + 1) / kFacets;
    const Vector3d b0(radius * std::cos(a0), radius * std::sin(a0), 0);
    const Vector3d b1(radius * std::cos(a1), radius * std::sin(a1), 0);
    AddQuad(&mesh, b0, b1, b1 + Vector3d(0, 0, -10), b0 + Vector3d(0, 0, -10));
  }
  const WorldModel world = OneObject(mesh);
  OraclePerception oracle(world, 6.5);
  int id = -1;
  for (int step = 0; step < 200; ++step) {  // once round the trunk at 2 m from its axis
    const double a = 2 * M_PI * step / 200.0 + 0.013;
    const Vector3d p(2 * std::cos(a), 2 * std::sin(a), -2);
    const PerceptionUpdate update = oracle.Update(0.0, p);
    ASSERT_EQ(update.planes.size(), 1u) << "step " << step;
    ExpectTrueDistances(world, oracle, update, p);
    // The normal is horizontal and within half a facet of the radial direction.
    EXPECT_NEAR(update.planes[0].n_I.z(), 0.0, 1e-12);
    EXPECT_GT(update.planes[0].n_I.dot(Vector3d(std::cos(a), std::sin(a), 0)), std::cos(M_PI / kFacets));
    if (id < 0) id = update.planes[0].id;
    EXPECT_EQ(update.planes[0].id, id) << "step " << step;
  }
}

TEST(OraclePerception, OutsideCornerIsOnePlaneThroughTheEdge) {
  TriangleMesh mesh;
  AddBox(&mesh, Vector3d(0, 0, -3), Vector3d(2, 2, 0));
  const WorldModel world = OneObject(mesh);
  OraclePerception oracle(world, 6.5);
  const Vector3d p(-1, -1, -1.5);
  const PerceptionUpdate update = oracle.Update(0.0, p);
  ASSERT_EQ(update.planes.size(), 1u);
  EXPECT_LT((update.planes[0].n_I - Vector3d(-1, -1, 0).normalized()).norm(), 1e-12);
  EXPECT_NEAR(update.planes[0].Distance(p), std::sqrt(2.0), 1e-12);
  EXPECT_LT((update.contacts_I[0] - Vector3d(0, 0, -1.5)).norm(), 1e-12);
  ExpectTrueDistances(world, oracle, update, p);
}

TEST(OraclePerception, FaceBuriedInAnOverlappingBoxGivesNoPlane) {
  // Box B's west face x = 1 lies inside box A (x in [0, 4]).
  WorldModel world;
  TriangleMesh a, b;
  AddBox(&a, Vector3d(0, -2, -3), Vector3d(4, 2, 0));
  AddBox(&b, Vector3d(1, -1, -2.5), Vector3d(6, 1, -0.5));
  world.objects.push_back(Object(0, a));
  world.objects.push_back(Object(1, b));
  const Vector3d p(-2, 0.2, -1.5);
  OraclePerception oracle(world, 6.5);
  const PerceptionUpdate update = oracle.Update(0.0, p);
  ASSERT_EQ(update.planes.size(), 1u);
  EXPECT_LT((update.planes[0].n_I - Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(update.planes[0].Distance(p), 2.0, 1e-12);
  ExpectTrueDistances(world, oracle, update, p);
  // Without the visibility test the buried face is a plane of its own, 3 m away, and so is A's
  // east face seen from inside A, 6 m away.
  OracleParams blind;
  blind.visible_only = false;
  OraclePerception see_through(world, 6.5, blind);
  const PerceptionUpdate all = see_through.Update(0.0, p);
  ASSERT_EQ(all.planes.size(), 3u);
  EXPECT_NEAR(all.planes[1].Distance(p), 3.0, 1e-12);
  EXPECT_NEAR(all.planes[2].Distance(p), 6.0, 1e-12);
}

TEST(OraclePerception, GeoreferencedRoomGivesTheSamePlanes) {
  const Vector3d offset(4.2e6, 3.1e5, -120.0);
  TriangleMesh mesh;
  AddBox(&mesh, Vector3d(-5, -4, -3) + offset, Vector3d(5, 4, 0) + offset, 4);
  const WorldModel world = OneObject(mesh);
  OraclePerception oracle(world, 6.5);
  const Vector3d p = Vector3d(2, 1, -1.2) + offset;
  const PerceptionUpdate update = oracle.Update(0.0, p);
  ASSERT_EQ(update.planes.size(), 5u);
  const Plane* east = Find(update, Vector3d(-1, 0, 0));
  ASSERT_NE(east, nullptr);
  EXPECT_NEAR(east->Distance(p), 3.0, 1e-6);
  ExpectTrueDistances(world, oracle, update, p);
}

TEST(OraclePerception, RefusesBadInputNamingIt) {
  TriangleMesh mesh;
  AddQuad(&mesh, Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(1, 1, 0), Vector3d(0, 1, 0));
  mesh.triangles.emplace_back(0, 1, 9);
  const auto error = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error([&] { OraclePerception(OneObject(mesh), 5.0); }),
            "world.objects[0].mesh.triangles[2] = (0, 1, 9): an index is out of range [0, 4)");
  mesh.triangles.pop_back();
  EXPECT_EQ(error([&] { OraclePerception(OneObject(mesh), 0.0); }),
            "oracle.range = 0: must be finite and > 0");
  OracleParams bad;
  bad.neighbourhood = -1;
  EXPECT_EQ(error([&] { OraclePerception(OneObject(mesh), 5.0, bad); }),
            "perception.oracle.neighbourhood = -1: must be finite and > 0");
}

}  // namespace
}  // namespace hoverguard
