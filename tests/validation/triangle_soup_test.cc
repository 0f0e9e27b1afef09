// Tests of src/validation/ground_truth.h on models built the way CAD and IFC exporters write
// them, each at the origin and 1e6 m from it, against brute force over every triangle:
//   house   walls and slabs as separate boxes merged into one mesh, overlapping at the corners,
//           every face with its own vertices (flat shading), every vertex jittered by up to
//           1e-7 m, and two walls that share an edge exactly (a non-manifold pair);
//   flipped the house with some boxes wound inside out and one box with a single face flipped;
//   quad    an open single-quad wall;   roof  a gable roof with no underside;
//   tjunction  a box with a sheet standing edge-on on its top face (a T-junction);
//   terrain a heightfield wound downward (its normals point into the ground).
// Checked at points in the gaps between parts, near corners and edges, inside parts and far
// away: the distance to within 1e-12 m at the origin and 1e-9 m at 1e6 m (double precision
// there: the spacing of doubles is 1.2e-10 m; measured 1.4e-14 and 1.6e-10 m); no
// "inside" except in the boxes proven closed (or below the terrain); sphere and capsule
// collisions exactly when brute force puts a triangle within the radius (or the centre inside).

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/validation/ground_truth.h"
#include "src/validation/point_triangle.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

using Eigen::AlignedBox3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kJitter = 1e-7;  // [m] per coordinate

// Distance from p to triangle (a, b, c), written independently of point_triangle.cc: the plane
// distance when p projects inside, else the nearest of the three edges.
double BruteTriangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a).normalized();
  const Vector3d q = p - n.dot(p - a) * n;  // projection on the plane
  const bool in = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                  (a - c).cross(q - c).dot(n) >= 0;
  if (in) return std::abs(n.dot(p - a));
  const auto edge = [&](const Vector3d& u, const Vector3d& v) {
    const double s = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + s * (v - u))).norm();
  };
  return std::min({edge(a, b), edge(b, c), edge(c, a)});
}

double BruteDistance(const TriangleMesh& mesh, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    best = std::min(best, BruteTriangleDistance(p, mesh.vertices_I[t[0]], mesh.vertices_I[t[1]], mesh.vertices_I[t[2]]));
  }
  return best;
}

double BruteSegmentDistance(const TriangleMesh& mesh, const Vector3d& s0, const Vector3d& s1) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    best = std::min(best, std::sqrt(ClosestPointsSegmentTriangle(s0, s1, mesh.vertices_I[t[0]], mesh.vertices_I[t[1]],
                                                                 mesh.vertices_I[t[2]]).squared_distance));
  }
  return best;
}

struct MeshBuilder {
  TriangleMesh mesh;
  std::mt19937_64 rng{42};
  Vector3d offset = Vector3d::Zero();

  int Vertex(const Vector3d& v, bool jitter = true) {
    Vector3d j = Vector3d::Zero();
    if (jitter) j = Vector3d(Uniform(rng, -kJitter, kJitter), Uniform(rng, -kJitter, kJitter), Uniform(rng, -kJitter, kJitter));
    mesh.vertices_I.push_back(v + offset + j);
    return static_cast<int>(mesh.vertices_I.size()) - 1;
  }
  // A quad with its own (jittered) vertices: two triangles, counter-clockwise as given.
  void Quad(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d, bool flip = false) {
    const int i = Vertex(a), j = Vertex(b), k = Vertex(c), l = Vertex(d);
    if (flip) {
      mesh.triangles.emplace_back(i, k, j);
      mesh.triangles.emplace_back(i, l, k);
    } else {
      mesh.triangles.emplace_back(i, j, k);
      mesh.triangles.emplace_back(i, k, l);
    }
  }
  // An axis-aligned box, flat shaded, wound outward (inward when flip); flip_face: one face
  // (0..5) wound the other way.
  void Box(const Vector3d& lo, const Vector3d& hi, bool flip = false, int flip_face = -1) {
    int face = 0;
    for (int k = 0; k < 3; ++k) {
      const int u = (k + 1) % 3, v = (k + 2) % 3;  // e_u x e_v = e_k
      for (int side = 0; side < 2; ++side, ++face) {
        auto corner = [&](double cu, double cv) {
          Vector3d x;
          x[k] = side ? hi[k] : lo[k];
          x[u] = cu;
          x[v] = cv;
          return x;
        };
        const Vector3d a = corner(lo[u], lo[v]), b = corner(hi[u], lo[v]), c = corner(hi[u], hi[v]), d = corner(lo[u], hi[v]);
        const bool reverse = (side == 0) != (flip != (face == flip_face));
        Quad(a, b, c, d, reverse);
      }
    }
  }
};

struct Part {
  AlignedBox3d box;
  bool proven = false;  // closed and consistently wound on its own: "inside" is allowed
};

struct Model {
  std::string name;
  ObjectKind kind = ObjectKind::kMesh;
  TriangleMesh mesh;
  std::vector<Part> parts;             // the boxes (for inside and for sample points)
  std::vector<Vector3d> interesting;   // corners and edges to sample near
  AlignedBox3d extent;
  int trusted_components = 0, flipped_components = 0;
  // terrain: z(x, y) on the triangulated grid (the test's own interpolation)
  std::function<double(double, double)> terrain_z;
};

AlignedBox3d Box(const Vector3d& lo, const Vector3d& hi) { return AlignedBox3d(lo, hi); }

// Walls and slabs (NED: z down; the ground floor slab at z in [0, 0.3], the roof slab at
// [-3.3, -3]).
std::vector<AlignedBox3d> HouseBoxes() {
  return {
      Box({-0.2, -0.2, 0.0}, {10.2, 8.2, 0.3}),     // floor slab
      Box({-0.2, -0.2, -3.3}, {10.2, 8.2, -3.0}),   // roof slab
      Box({-0.2, -0.2, -3.15}, {0.2, 8.2, 0.15}),   // west wall, into both slabs
      Box({9.8, -0.2, -3.15}, {10.2, 8.2, 0.15}),   // east wall
      Box({0.0, -0.2, -3.15}, {10.0, 0.2, 0.15}),   // south wall, overlapping both at the corners
      Box({0.0, 7.8, -3.15}, {5.0, 8.2, 0.15}),     // north wall, west half
      Box({5.0, 7.8, -3.15}, {10.0, 8.2, 0.15}),    // north wall, east half: shares an end face's edges
      Box({4.9, 0.2, -3.0}, {5.1, 5.0, 0.0}),       // an inner wall between the slabs, touching them
  };
}

Model House(const Vector3d& offset, bool flipped_parts) {
  Model m;
  m.name = flipped_parts ? "flipped-house" : "house";
  MeshBuilder b;
  b.offset = offset;
  const std::vector<AlignedBox3d> boxes = HouseBoxes();
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const bool flip = flipped_parts && (i == 0 || i == 3);
    const int flip_face = flipped_parts && i == 4 ? 2 : -1;  // mixed winding within one box
    b.Box(boxes[i].min(), boxes[i].max(), flip, flip_face);
    Part part;
    part.box = AlignedBox3d(boxes[i].min() + offset, boxes[i].max() + offset);
    // The two north-wall halves share an edge (their common end face's edges coincide after
    // welding): a non-manifold pair, not proven. The mixed-winding box is not either.
    part.proven = i != 5 && i != 6 && flip_face < 0;
    m.parts.push_back(part);
    if (part.proven) ++m.trusted_components;
    if (part.proven && flip) ++m.flipped_components;
    for (int c = 0; c < 8; ++c) m.interesting.push_back(part.box.corner(static_cast<AlignedBox3d::CornerType>(c)));
  }
  m.mesh = b.mesh;
  m.extent = m.mesh.Bounds();
  return m;
}

Model Quad(const Vector3d& offset) {
  Model m;
  m.name = "quad";
  MeshBuilder b;
  b.offset = offset;
  b.Quad({0, 0, 0}, {4, 0, 0}, {4, 0, -3}, {0, 0, -3});
  m.mesh = b.mesh;
  for (const Vector3d& v : m.mesh.vertices_I) m.interesting.push_back(v);
  m.extent = m.mesh.Bounds();
  return m;
}

Model Roof(const Vector3d& offset) {
  Model m;
  m.name = "roof";
  MeshBuilder b;
  b.offset = offset;
  // Two slopes and two gables over x in [0, 6], y in [0, 4], eaves at z = 0, ridge at z = -2.
  const Vector3d e00(0, 0, 0), e10(6, 0, 0), e11(6, 4, 0), e01(0, 4, 0), r0(0, 2, -2), r1(6, 2, -2);
  b.Quad(e00, e10, r1, r0);
  b.Quad(e11, e01, r0, r1);
  const int i = b.Vertex(e00), j = b.Vertex(r0), k = b.Vertex(e01);
  b.mesh.triangles.emplace_back(i, j, k);
  const int l = b.Vertex(e10), n = b.Vertex(e11), o = b.Vertex(r1);
  b.mesh.triangles.emplace_back(l, n, o);
  m.mesh = b.mesh;
  for (const Vector3d& v : {e00, e10, e11, e01, r0, r1}) m.interesting.push_back(v + offset);
  m.interesting.push_back(Vector3d(3, 2, -0.5) + offset);  // under the roof: not inside
  m.extent = m.mesh.Bounds();
  return m;
}

Model TJunction(const Vector3d& offset) {
  Model m;
  m.name = "tjunction";
  MeshBuilder b;
  b.offset = offset;
  b.Box({0, 0, 0}, {4, 4, 1});
  // A sheet standing on the top face (z = 0) along x = 2, its bottom edge inside that face.
  b.Quad({2, 1, 0}, {2, 3, 0}, {2, 3, -2}, {2, 1, -2});
  m.mesh = b.mesh;
  m.parts.push_back({AlignedBox3d(Vector3d(0, 0, 0) + offset, Vector3d(4, 4, 1) + offset), true});
  m.trusted_components = 1;
  for (const Vector3d& v : {Vector3d(2, 1, 0), Vector3d(2, 3, 0), Vector3d(2, 2, 0), Vector3d(2, 2, -1)}) {
    m.interesting.push_back(v + offset);
  }
  m.extent = m.mesh.Bounds();
  return m;
}

Model Terrain(const Vector3d& offset) {
  Model m;
  m.name = "terrain";
  m.kind = ObjectKind::kHeightfield;
  const int n = 21;
  const double step = 1.0;
  const auto h = [](double x, double y) { return -2.0 * std::sin(0.4 * x) * std::cos(0.3 * y) - 1.0; };
  MeshBuilder b;
  b.offset = offset;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) b.Vertex(Vector3d(i * step, j * step, h(i * step, j * step)), false);
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const int v00 = j * n + i, v10 = v00 + 1, v01 = v00 + n, v11 = v01 + 1;
      // (e_x, e_y) ordering gives a +z (downward, NED) normal: wound into the ground.
      b.mesh.triangles.emplace_back(v00, v10, v11);
      b.mesh.triangles.emplace_back(v00, v11, v01);
    }
  }
  m.mesh = b.mesh;
  m.terrain_z = [h, step, n, offset](double x, double y) {
    const double u = (x - offset.x()) / step, v = (y - offset.y()) / step;
    if (u < 0 || v < 0 || u > n - 1 || v > n - 1) return std::numeric_limits<double>::quiet_NaN();
    const int i = std::min(static_cast<int>(u), n - 2), j = std::min(static_cast<int>(v), n - 2);
    const double fu = u - i, fv = v - j;
    const double z00 = h(i * step, j * step), z10 = h((i + 1) * step, j * step);
    const double z01 = h(i * step, (j + 1) * step), z11 = h((i + 1) * step, (j + 1) * step);
    // Triangles (00, 10, 11) below the diagonal fu >= fv, (00, 11, 01) above it.
    const double z = fu >= fv ? z00 + fu * (z10 - z00) + fv * (z11 - z10) : z00 + fv * (z01 - z00) + fu * (z11 - z01);
    return z + offset.z();
  };
  for (int k = 0; k < 20; ++k) m.interesting.push_back(Vector3d(k, 20 - k, h(k, 20 - k)) + offset);
  m.extent = m.mesh.Bounds();
  return m;
}

std::vector<Vector3d> SamplePoints(const Model& m, std::mt19937_64& rng) {
  std::vector<Vector3d> points;
  const Vector3d lo = m.extent.min() - Vector3d::Constant(1.5), hi = m.extent.max() + Vector3d::Constant(1.5);
  for (int i = 0; i < 300; ++i) {
    points.emplace_back(Uniform(rng, lo.x(), hi.x()), Uniform(rng, lo.y(), hi.y()), Uniform(rng, lo.z(), hi.z()));
  }
  for (const Vector3d& c : m.interesting) {  // near corners, edges and junctions
    for (int i = 0; i < 6; ++i) {
      const double r = i < 3 ? 0.02 : 0.3;
      points.push_back(c + Vector3d(Uniform(rng, -r, r), Uniform(rng, -r, r), Uniform(rng, -r, r)));
    }
  }
  for (const Part& part : m.parts) {  // deep inside the parts, and in the gaps between them
    for (int i = 0; i < 4; ++i) {
      const Vector3d a = part.box.min(), b = part.box.max();
      points.emplace_back(Uniform(rng, a.x(), b.x()), Uniform(rng, a.y(), b.y()), Uniform(rng, a.z(), b.z()));
    }
  }
  for (int i = 0; i < 20; ++i) {  // far away
    points.push_back(m.extent.center() + 60.0 * Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)));
  }
  return points;
}

// Whether p may be called inside: strictly inside a proven box (by more than the jitter), or
// below the terrain.
enum class Truth { kOutside, kInside, kEither };
Truth ExpectedInside(const Model& m, const Vector3d& p) {
  if (m.kind == ObjectKind::kHeightfield) {
    const double z = m.terrain_z(p.x(), p.y());
    if (std::isnan(z)) return Truth::kOutside;
    if (std::abs(p.z() - z) < 1e-6) return Truth::kEither;
    return p.z() > z ? Truth::kInside : Truth::kOutside;
  }
  bool either = false;
  for (const Part& part : m.parts) {
    if (!part.proven) continue;
    const Vector3d depth = (p - part.box.min()).cwiseMin(part.box.max() - p);
    if (depth.minCoeff() > 1e-6) return Truth::kInside;
    if (depth.minCoeff() > -1e-6) either = true;
  }
  return either ? Truth::kEither : Truth::kOutside;
}

std::vector<Model> Models(const Vector3d& offset) {
  return {House(offset, false), House(offset, true), Quad(offset), Roof(offset), TJunction(offset), Terrain(offset)};
}

WorldModel WorldOf(const Model& m) {
  WorldModel world;
  world.source = m.name;
  WorldObject object;
  object.id = 0;
  object.name = m.name;
  object.kind = m.kind;
  object.mesh = m.mesh;
  world.objects.push_back(object);
  return world;
}

class TriangleSoup : public ::testing::TestWithParam<double> {};

TEST_P(TriangleSoup, TopologyIsProvenOnlyForClosedConsistentlyWoundParts) {
  const Vector3d offset = Vector3d::Constant(GetParam());
  for (const Model& m : Models(offset)) {
    const GroundTruth truth(WorldOf(m));
    const ObjectTopology& topo = truth.Topology().at(0);
    SCOPED_TRACE(m.name);
    if (m.kind == ObjectKind::kHeightfield) {
      EXPECT_EQ(topo.inside_test, InsideTest::kBelowSheet);
      EXPECT_EQ(topo.TrustedComponents(), 0);
      continue;
    }
    EXPECT_EQ(topo.TrustedComponents(), m.trusted_components);
    EXPECT_EQ(topo.FlippedComponents(), m.flipped_components);
    // Flat shading repeats every vertex per face: welding must join them.
    if (m.name != "quad") { EXPECT_LT(topo.welded_vertices, static_cast<int>(m.mesh.vertices_I.size())); }
  }
  const Model house = House(offset, false);
  const GroundTruth truth(WorldOf(house));
  const ObjectTopology& topo = truth.Topology().at(0);
  // 6 single boxes, 1 non-manifold pair (the north wall halves): 7 components, 6 closed.
  EXPECT_EQ(topo.components.size(), 7u);
  EXPECT_EQ(topo.ClosedComponents(), 6);
  EXPECT_EQ(topo.inside_test, InsideTest::kSomeComponents);
  EXPECT_EQ(topo.welded_vertices, 8 * 8 - 4);  // 8 corners per box, 4 shared by the halves
}

TEST_P(TriangleSoup, ClearanceMatchesBruteForceAndInsideOnlyInProvenParts) {
  const Vector3d offset = Vector3d::Constant(GetParam());
  const double tol = GetParam() == 0.0 ? 1e-12 : 1e-9;  // measured: 1.4e-14, 1.6e-10
  std::mt19937_64 rng(11);
  for (const Model& m : Models(offset)) {
    SCOPED_TRACE(m.name);
    const GroundTruth truth(WorldOf(m));
    int insides = 0, checked = 0;
    for (const Vector3d& p : SamplePoints(m, rng)) {
      const double brute = BruteDistance(m.mesh, p);
      const ClearanceResult r = truth.Clearance(p, std::numeric_limits<double>::infinity());
      ASSERT_EQ(r.obstacles.size(), 1u);
      const ObstacleClearance& o = r.obstacles[0];
      EXPECT_NEAR(o.distance, brute, tol) << p.transpose();
      EXPECT_NEAR((o.closest_point_I - p).norm(), o.distance, tol);
      const Truth expected = ExpectedInside(m, p);
      if (expected != Truth::kEither) {
        EXPECT_EQ(o.inside, expected == Truth::kInside) << p.transpose();
        ++checked;
      }
      EXPECT_EQ(o.signed_distance, o.inside ? -o.distance : o.distance);
      // Clearance is negative only inside.
      EXPECT_EQ(r.min_clearance < 0.0, o.inside);
      insides += o.inside;
      // A bounded query agrees: the object is reported iff within the radius or p is inside.
      const ClearanceResult bounded = truth.Clearance(p, 1.0);
      if (std::abs(brute - 1.0) > 1e-7) { EXPECT_EQ(bounded.obstacles.size() == 1, brute < 1.0 || o.inside); }
      if (!bounded.obstacles.empty()) { EXPECT_NEAR(bounded.obstacles[0].distance, brute, tol); }
    }
    EXPECT_GT(checked, 300);
    if (m.trusted_components > 0 || m.kind == ObjectKind::kHeightfield) {
      EXPECT_GT(insides, 0);
    } else {
      EXPECT_EQ(insides, 0);
    }
  }
}

TEST_P(TriangleSoup, SphereAndCapsuleCollideExactlyWhenBruteForceSaysSo) {
  const Vector3d offset = Vector3d::Constant(GetParam());
  std::mt19937_64 rng(12);
  for (const Model& m : Models(offset)) {
    SCOPED_TRACE(m.name);
    const GroundTruth truth(WorldOf(m));
    int hits = 0, misses = 0;
    for (const Vector3d& p : SamplePoints(m, rng)) {
      const double r = Uniform(rng, 0.05, 0.6);
      const Truth inside = ExpectedInside(m, p);
      // Sphere: a triangle within r, or the centre inside a proven part.
      const double d = BruteDistance(m.mesh, p);
      if (std::abs(d - r) > 1e-7 && inside != Truth::kEither) {
        const CollisionCheck c = truth.Collide(VehicleShape::Sphere(r), p, Quaterniond::Identity());
        EXPECT_EQ(c.collides, d <= r || inside == Truth::kInside) << p.transpose() << " d " << d << " r " << r;
        if (c.collides && !c.contacts[0].shape_inside) {
          // The contact is a surface point of the overlap.
          EXPECT_LE((c.contacts[0].point_I - p).norm(), r + 1e-9);
          EXPECT_NEAR(BruteDistance(m.mesh, c.contacts[0].point_I), 0.0, 1e-8);
        }
        if (c.collides && c.contacts[0].shape_inside) { EXPECT_EQ(inside, Truth::kInside); }
        (c.collides ? hits : misses)++;
      }
      // Capsule of a random attitude: segment distance <= r.
      const Quaterniond q(Eigen::AngleAxisd(Uniform(rng, 0, M_PI), Vector3d(Uniform(rng, -1, 1), 0.3, 1).normalized()));
      const VehicleShape capsule = VehicleShape::Capsule(r, 0.8, BodyAxis::kX);
      const Vector3d half = q * Vector3d(0.4, 0, 0);
      const double ds = BruteSegmentDistance(m.mesh, p - half, p + half);
      if (std::abs(ds - r) > 1e-7 && inside != Truth::kEither) {
        const CollisionCheck c = truth.Collide(capsule, p, q);
        // A capsule with no triangle near is inside a proven part iff its centre is.
        EXPECT_EQ(c.collides, ds <= r || inside == Truth::kInside) << p.transpose();
        const double own = truth.ShapeClearance(capsule, p, q, 10.0);
        if (ds < 10.0 && inside == Truth::kOutside) { EXPECT_NEAR(own, ds - r, 1e-8); }
        if (inside == Truth::kInside) { EXPECT_LT(own, 0.0); }
      }
    }
    EXPECT_GT(hits, 10);
    EXPECT_GT(misses, 10);
  }
}

TEST_P(TriangleSoup, SweptSphereCollidesExactlyWhenItsChordComesWithinTheRadius) {
  const Vector3d offset = Vector3d::Constant(GetParam());
  std::mt19937_64 rng(13);
  for (const Model& m : Models(offset)) {
    SCOPED_TRACE(m.name);
    const GroundTruth truth(WorldOf(m));
    for (const Vector3d& p0 : SamplePoints(m, rng)) {
      const Vector3d p1 = p0 + 0.5 * Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
      const double r = 0.2;
      const double d = BruteSegmentDistance(m.mesh, p0, p1);
      if (std::abs(d - r) < 1e-7 || ExpectedInside(m, 0.5 * (p0 + p1)) != Truth::kOutside) continue;
      const CollisionCheck c = truth.SweptCollide(VehicleShape::Sphere(r), p0, p1);
      EXPECT_EQ(c.collides, d <= r);
      if (c.collides) { EXPECT_NEAR(c.contacts[0].distance, d, 1e-8); }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AtTheOriginAndFarFromIt, TriangleSoup, ::testing::Values(0.0, 1e6));

TEST(TriangleSoup, AHeightfieldWoundDownwardIsSolidOnlyBelowItsSurface) {
  const Model m = Terrain(Vector3d::Zero());
  const GroundTruth truth(WorldOf(m));
  // 5 m above the hill top at (4, 0): clear, not inside (an inside test by winding says inside).
  const Vector3d above(4.0, 0.5, m.terrain_z(4.0, 0.5) - 5.0);
  const ClearanceResult r = truth.Clearance(above, 10.0);
  ASSERT_EQ(r.obstacles.size(), 1u);
  EXPECT_FALSE(r.obstacles[0].inside);
  EXPECT_FALSE(truth.Collide(VehicleShape::Sphere(0.35), above, Quaterniond::Identity()).collides);
  // 4 m below the surface, the nearest surface farther than the query's radius: inside, and
  // the clearance is the (negative) depth, not "nothing near".
  const Vector3d below(10.0, 10.0, m.terrain_z(10.0, 10.0) + 4.0);
  const ClearanceResult deep = truth.Clearance(below, 1.0);
  ASSERT_EQ(deep.obstacles.size(), 1u);
  EXPECT_TRUE(deep.obstacles[0].inside);
  EXPECT_NEAR(deep.min_clearance, -BruteDistance(m.mesh, below), 1e-9);
  const CollisionCheck c = truth.Collide(VehicleShape::Sphere(0.35), below, Quaterniond::Identity());
  ASSERT_TRUE(c.collides);
  EXPECT_TRUE(c.contacts[0].shape_inside);
}

}  // namespace
}  // namespace hoverguard
