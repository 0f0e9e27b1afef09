// Tests of src/validation/point_triangle.h: every Voronoi region against its closed form, and
// random triangles against a dense sampling of the triangle; segment-triangle closest points
// against closed forms (crossing, parallel, edge-edge) and against a dense sampling of the
// segment, at the origin and 1e6 m from it.

#include "src/validation/point_triangle.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "src/world/generators.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;

// The right triangle a = 0, b = 2 e1, c = 2 e2 in z = 0, queried from height h.
struct RegionCase {
  Vector3d p;
  Vector3d expected_point;
  TriangleFeature feature;
};

TEST(ClosestPointOnTriangle, EachRegionGivesItsClosedFormPointAndFeature) {
  const Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  const double h = 0.7;
  const RegionCase cases[] = {
      {{0.5, 0.5, h}, {0.5, 0.5, 0}, TriangleFeature::kFace},
      {{-1, -0.5, h}, a, TriangleFeature::kVertex0},
      {{3, -1, h}, b, TriangleFeature::kVertex1},
      {{-1, 3, h}, c, TriangleFeature::kVertex2},
      {{1.2, -1, h}, {1.2, 0, 0}, TriangleFeature::kEdge01},
      {{2, 2, h}, {1, 1, 0}, TriangleFeature::kEdge12},     // foot of the perpendicular on x + y = 2
      {{-1, 0.4, h}, {0, 0.4, 0}, TriangleFeature::kEdge20},
  };
  for (const RegionCase& rc : cases) {
    const TriangleClosestPoint out = ClosestPointOnTriangle(rc.p, a, b, c);
    EXPECT_EQ(out.feature, rc.feature) << rc.p.transpose();
    EXPECT_NEAR((out.point - rc.expected_point).norm(), 0.0, 1e-15) << rc.p.transpose();
    EXPECT_NEAR(out.squared_distance, (rc.p - rc.expected_point).squaredNorm(), 1e-14);
    EXPECT_NEAR(out.barycentric.sum(), 1.0, 1e-15);
    EXPECT_NEAR((out.barycentric[0] * a + out.barycentric[1] * b + out.barycentric[2] * c -
                 out.point).norm(), 0.0, 1e-15);
  }
}

TEST(ClosestPointOnTriangle, PointOnTheTriangleIsAtDistanceZero) {
  const Vector3d a(1, 2, 3), b(4, 2, 3), c(1, 6, 3);
  const TriangleClosestPoint out = ClosestPointOnTriangle(Vector3d(2, 3, 3), a, b, c);
  EXPECT_EQ(out.squared_distance, 0.0);
  EXPECT_EQ(out.feature, TriangleFeature::kFace);
  EXPECT_EQ(ClosestPointOnTriangle(b, a, b, c).feature, TriangleFeature::kVertex1);
  EXPECT_EQ(ClosestPointOnTriangle(b, a, b, c).squared_distance, 0.0);
}

// Dense barycentric sampling: the routine's point is a point of the triangle, no sample is
// closer, and the best sample is no farther than the grid spacing allows.
TEST(ClosestPointOnTriangle, NoPointOfADenseSamplingIsCloserOnRandomTriangles) {
  std::mt19937_64 rng(20240611);
  const int n = 150;  // samples per edge
  for (int trial = 0; trial < 200; ++trial) {
    Vector3d v[3], p;
    for (Vector3d* x : {&v[0], &v[1], &v[2], &p}) {
      *x = Vector3d(Uniform(rng, -2, 2), Uniform(rng, -2, 2), Uniform(rng, -2, 2));
    }
    const TriangleClosestPoint out = ClosestPointOnTriangle(p, v[0], v[1], v[2]);
    EXPECT_GE(out.barycentric.minCoeff(), -1e-12);
    EXPECT_NEAR(out.barycentric.sum(), 1.0, 1e-12);
    double best = INFINITY;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Vector3d q = v[0] + (v[1] - v[0]) * (double(i) / n) + (v[2] - v[0]) * (double(j) / n);
        best = std::min(best, (p - q).norm());
      }
    }
    const double longest =
        std::max({(v[1] - v[0]).norm(), (v[2] - v[0]).norm(), (v[2] - v[1]).norm()});
    const double d = std::sqrt(out.squared_distance);
    EXPECT_LE(d, best + 1e-12) << "trial " << trial;
    EXPECT_GE(d, best - 2.0 * longest / n) << "trial " << trial;
  }
}

TEST(ClosestPointOnTriangle, StaysAccurateFarFromTheOrigin) {
  const Vector3d offset(3e5, -2e5, 1e4);  // a 300 km-wide world's corner
  const Vector3d a = offset, b = offset + Vector3d(0.1, 0, 0), c = offset + Vector3d(0, 0.1, 0);
  const TriangleClosestPoint out =
      ClosestPointOnTriangle(offset + Vector3d(0.02, 0.03, 0.25), a, b, c);
  EXPECT_EQ(out.feature, TriangleFeature::kFace);
  EXPECT_NEAR(std::sqrt(out.squared_distance), 0.25, 1e-9);
  EXPECT_NEAR((out.point - (offset + Vector3d(0.02, 0.03, 0))).norm(), 0.0, 1e-9);
}

// Brute force: the segment sampled every 1/n, each sample's exact point-triangle distance.
double SampledSegmentDistance(const Vector3d& s0, const Vector3d& s1, const Vector3d& a, const Vector3d& b,
                              const Vector3d& c, int n) {
  double best = INFINITY;
  for (int i = 0; i <= n; ++i) {
    const Vector3d x = s0 + (static_cast<double>(i) / n) * (s1 - s0);
    best = std::min(best, std::sqrt(ClosestPointOnTriangle(x, a, b, c).squared_distance));
  }
  return best;
}

TEST(ClosestPointsSegmentTriangle, ClosedFormsForCrossingParallelAndEdgeCases) {
  const Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  // Crossing the face at (0.5, 0.5, 0): distance 0, the crossing point, its parameter.
  SegmentTriangleClosestPoints r = ClosestPointsSegmentTriangle({0.5, 0.5, -1}, {0.5, 0.5, 3}, a, b, c);
  EXPECT_EQ(r.squared_distance, 0.0);
  EXPECT_NEAR((r.on_triangle - Vector3d(0.5, 0.5, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(r.segment_parameter, 0.25, 1e-15);
  // Parallel to the face, 0.7 above it: 0.7.
  r = ClosestPointsSegmentTriangle({0.2, 0.2, 0.7}, {0.9, 0.5, 0.7}, a, b, c);
  EXPECT_NEAR(std::sqrt(r.squared_distance), 0.7, 1e-15);
  // Passing the hypotenuse x + y = 2 crosswise, 0.5 above the plane and outside the triangle:
  // the segment (1.5, 1.5, z) for z in [-1, 1] is sqrt(2)/2 from the edge's point (1, 1, 0).
  r = ClosestPointsSegmentTriangle({1.5, 1.5, -1}, {1.5, 1.5, 1}, a, b, c);
  EXPECT_NEAR(std::sqrt(r.squared_distance), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR((r.on_triangle - Vector3d(1, 1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.on_segment - Vector3d(1.5, 1.5, 0)).norm(), 0.0, 1e-15);
  // A point (s0 = s1) is ClosestPointOnTriangle.
  r = ClosestPointsSegmentTriangle({3, -1, 0.4}, {3, -1, 0.4}, a, b, c);
  EXPECT_NEAR(r.squared_distance, ClosestPointOnTriangle({3, -1, 0.4}, a, b, c).squared_distance, 1e-15);
}

TEST(ClosestPointsSegmentTriangle, RandomSegmentsMatchADenseSamplingAtTheOriginAndFarFromIt) {
  std::mt19937_64 rng(7);
  for (const double offset : {0.0, 1e6}) {
    const Vector3d o = Vector3d::Constant(offset);
    int crossings = 0;
    for (int i = 0; i < 400; ++i) {
      Vector3d v[5];
      for (Vector3d& x : v) x = Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
      if ((v[1] - v[0]).cross(v[2] - v[0]).norm() < 0.05) continue;
      const SegmentTriangleClosestPoints r =
          ClosestPointsSegmentTriangle(v[3] + o, v[4] + o, v[0] + o, v[1] + o, v[2] + o);
      const double d = std::sqrt(r.squared_distance);
      crossings += d == 0.0;
      const int n = 4000;
      const double sampled = SampledSegmentDistance(v[3], v[4], v[0], v[1], v[2], n);
      // The sampled minimum is >= the true one and exceeds it by at most half a sample spacing.
      const double spacing = (v[4] - v[3]).norm() / n;
      const double tol = offset == 0.0 ? 1e-12 : 1e-9;
      EXPECT_LE(d, sampled + tol) << i;
      EXPECT_GE(d, sampled - 0.5 * spacing - tol) << i;
      // The reported points are where they say, and that far apart.
      EXPECT_NEAR(((r.on_segment - o) - (v[3] + r.segment_parameter * (v[4] - v[3]))).norm(), 0.0, 1e-9);
      EXPECT_NEAR((r.on_segment - r.on_triangle).norm(), d, 1e-9);
      EXPECT_NEAR(std::sqrt(ClosestPointOnTriangle(r.on_triangle - o, v[0], v[1], v[2]).squared_distance), 0.0, 1e-9);
    }
    EXPECT_GT(crossings, 10);  // the crossing branch was exercised
  }
}

}  // namespace
}  // namespace hoverguard
