#include "src/world/primitives.h"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

// Every directed edge appears exactly once and its reverse exactly once: the surface is closed
// (each edge shared by exactly two triangles) and consistently oriented.
void ExpectClosedAndConsistentlyOriented(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
    const auto reverse = directed.find({edge.second, edge.first});
    ASSERT_NE(reverse, directed.end()) << "edge " << edge.first << "-" << edge.second << " open";
    EXPECT_EQ(reverse->second, 1);
  }
}

// Divergence theorem: V = (1/6) sum over outward triangles of a . (b x c).
double EnclosedVolume(const TriangleMesh& mesh) {
  double volume = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    volume += mesh.vertices_I[t[0]].dot(mesh.vertices_I[t[1]].cross(mesh.vertices_I[t[2]]));
  }
  return volume / 6.0;
}

// For a convex solid around `inside`, every outward normal points away from it.
void ExpectNormalsPointAwayFrom(const TriangleMesh& mesh, const Eigen::Vector3d& inside) {
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices_I[t[0]];
    const Eigen::Vector3d n = (mesh.vertices_I[t[1]] - a).cross(mesh.vertices_I[t[2]] - a);
    const Eigen::Vector3d centroid =
        (a + mesh.vertices_I[t[1]] + mesh.vertices_I[t[2]]) / 3.0;
    EXPECT_GT(n.dot(centroid - inside), 0.0) << t.transpose();
  }
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  pose.translation() = p;
  return pose;
}

TEST(MakeBox, IsClosedOutwardWithExactVolumeAndBounds) {
  const Eigen::Vector3d p(1, -2, 3);
  const WorldObject box = MakeBox("b", Pose(p, 0, Eigen::Vector3d::UnitZ()), {2, 3, 4});
  EXPECT_EQ(box.kind, ObjectKind::kBox);
  EXPECT_EQ(box.name, "b");
  EXPECT_EQ(box.size, Eigen::Vector3d(2, 3, 4));
  EXPECT_EQ(box.pose_IO.translation(), p);
  EXPECT_EQ(box.mesh.triangles.size(), 12u);
  ExpectClosedAndConsistentlyOriented(box.mesh);
  ExpectNormalsPointAwayFrom(box.mesh, p);
  EXPECT_NEAR(EnclosedVolume(box.mesh), 24.0, 1e-12);
  const Eigen::AlignedBox3d bounds = box.mesh.Bounds();
  EXPECT_TRUE(bounds.min().isApprox(Eigen::Vector3d(0, -3.5, 1)));
  EXPECT_TRUE(bounds.max().isApprox(Eigen::Vector3d(2, -0.5, 5)));
}

TEST(MakeBox, RotatedBoxKeepsVolumeAndTurnsItsBounds) {
  // 90 degrees about z swaps the x and y extents.
  const WorldObject box = MakeBox("b", Pose({0, 0, 0}, M_PI / 2, Eigen::Vector3d::UnitZ()), {2, 6, 1});
  ExpectClosedAndConsistentlyOriented(box.mesh);
  EXPECT_NEAR(EnclosedVolume(box.mesh), 12.0, 1e-12);
  const Eigen::AlignedBox3d bounds = box.mesh.Bounds();
  EXPECT_NEAR(bounds.max().x(), 3.0, 1e-12);
  EXPECT_NEAR(bounds.max().y(), 1.0, 1e-12);
  EXPECT_NEAR(bounds.max().z(), 0.5, 1e-12);
}

TEST(MakeBox, RefusesNonPositiveExtents) {
  EXPECT_THROW(MakeBox("b", Eigen::Isometry3d::Identity(), {1, -1, 1}), std::invalid_argument);
  EXPECT_THROW(MakeBox("b", Eigen::Isometry3d::Identity(), {1, 0, 1}), std::invalid_argument);
  try {
    MakeBox("wall", Eigen::Isometry3d::Identity(), {1, 1, std::nan("")});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wall.size[2] = nan"), std::string::npos) << e.what();
  }
}

TEST(MakeCylinder, IsClosedOutwardWithThePolygonPrismVolume) {
  for (int segments : {3, 7, 32}) {
    const double r = 0.4, length = 5.0;
    const Eigen::Vector3d p(3, 4, -2.5);
    // Axis tilted: O's z along (1, 1, 0) / sqrt(2).
    const WorldObject cyl =
        MakeCylinder("c", Pose(p, M_PI / 2, Eigen::Vector3d(1, -1, 0)), r, length, segments);
    EXPECT_EQ(cyl.kind, ObjectKind::kCylinder);
    EXPECT_EQ(cyl.size, Eigen::Vector3d(r, r, length));
    EXPECT_EQ(cyl.mesh.triangles.size(), 4u * segments);
    ExpectClosedAndConsistentlyOriented(cyl.mesh);
    ExpectNormalsPointAwayFrom(cyl.mesh, p);
    const double analytic = 0.5 * segments * r * r * std::sin(2 * M_PI / segments) * length;
    EXPECT_NEAR(EnclosedVolume(cyl.mesh), analytic, 1e-12 * analytic) << segments;
  }
}

TEST(MakeCylinder, VerticalTrunkBoundsAreRadiusAndLength) {
  const WorldObject cyl =
      MakeCylinder("t", Pose({10, 0, -3}, 0, Eigen::Vector3d::UnitZ()), 0.5, 6.0, 4);
  const Eigen::AlignedBox3d bounds = cyl.mesh.Bounds();
  // With 4 segments the rim vertices sit at angles 0, 90, 180, 270 degrees.
  EXPECT_TRUE(bounds.min().isApprox(Eigen::Vector3d(9.5, -0.5, -6)));
  EXPECT_TRUE(bounds.max().isApprox(Eigen::Vector3d(10.5, 0.5, 0)));
}

TEST(MakeCylinder, RefusesBadArguments) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_THROW(MakeCylinder("c", I, 1, 1, 2), std::invalid_argument);
  EXPECT_THROW(MakeCylinder("c", I, -1, 1), std::invalid_argument);
  EXPECT_THROW(MakeCylinder("c", I, 1, 0), std::invalid_argument);
  EXPECT_THROW(MakeCylinder("c", I, 1, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

TEST(MakeSphere, GeodesicSphereIsClosedOutwardOnTheSphere) {
  const Eigen::Vector3d c(-1, 2, -7);
  const double r = 1.5;
  const WorldObject sphere = MakeSphere("s", c, r, 3);
  EXPECT_EQ(sphere.kind, ObjectKind::kSphere);
  EXPECT_EQ(sphere.size, Eigen::Vector3d::Constant(r));
  EXPECT_EQ(sphere.pose_IO.translation(), c);
  EXPECT_EQ(sphere.mesh.triangles.size(), 20u * 64u);
  EXPECT_EQ(sphere.mesh.vertices_I.size(), 10u * 64u + 2u);  // Euler: V = F/2 + 2
  for (const Eigen::Vector3d& v : sphere.mesh.vertices_I) EXPECT_NEAR((v - c).norm(), r, 1e-12);
  ExpectClosedAndConsistentlyOriented(sphere.mesh);
  ExpectNormalsPointAwayFrom(sphere.mesh, c);
  const double analytic = 4.0 / 3.0 * M_PI * r * r * r;
  const double volume = EnclosedVolume(sphere.mesh);
  EXPECT_LT(volume, analytic);  // inscribed
  EXPECT_NEAR(volume, analytic, 0.01 * analytic);
  // Subdivision 0 is the icosahedron: V = (5/12)(3 + sqrt 5) a^3 with a = r / sin(2 pi / 5).
  const double a = r / std::sin(2 * M_PI / 5);
  EXPECT_NEAR(EnclosedVolume(MakeSphere("s", c, r, 0).mesh),
              5.0 / 12.0 * (3 + std::sqrt(5.0)) * a * a * a, 1e-9);
  const Eigen::AlignedBox3d bounds = sphere.mesh.Bounds();
  EXPECT_TRUE(bounds.max().isApprox(c + Eigen::Vector3d::Constant(r), 1e-2));
  EXPECT_TRUE(bounds.min().isApprox(c - Eigen::Vector3d::Constant(r), 1e-2));
}

TEST(MakeSphere, RefusesBadArguments) {
  EXPECT_THROW(MakeSphere("s", {0, 0, 0}, 0), std::invalid_argument);
  EXPECT_THROW(MakeSphere("s", {0, 0, 0}, 1, -1), std::invalid_argument);
  EXPECT_THROW(MakeSphere("s", {0, std::nan(""), 0}, 1), std::invalid_argument);
}

TEST(MakeGroundPlane, SquareAtGroundDepthFacingUp) {
  const WorldObject ground = MakeGroundPlane("g", 2.0, 100.0);
  EXPECT_EQ(ground.kind, ObjectKind::kGroundPlane);
  EXPECT_EQ(ground.size, Eigen::Vector3d(100, 100, 0));
  EXPECT_EQ(ground.pose_IO.translation(), Eigen::Vector3d(0, 0, 2));
  ASSERT_EQ(ground.mesh.triangles.size(), 2u);
  double area = 0;
  for (const Eigen::Vector3i& t : ground.mesh.triangles) {
    const Eigen::Vector3d& a = ground.mesh.vertices_I[t[0]];
    const Eigen::Vector3d n =
        (ground.mesh.vertices_I[t[1]] - a).cross(ground.mesh.vertices_I[t[2]] - a);
    EXPECT_LT(n.z(), 0.0);  // up in NED is -e3
    EXPECT_NEAR(n.normalized().z(), -1.0, 1e-15);
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 1e4, 1e-9);
  const Eigen::AlignedBox3d bounds = ground.mesh.Bounds();
  EXPECT_EQ(bounds.min(), Eigen::Vector3d(-50, -50, 2));
  EXPECT_EQ(bounds.max(), Eigen::Vector3d(50, 50, 2));
  EXPECT_THROW(MakeGroundPlane("g", 0, -1), std::invalid_argument);
  EXPECT_THROW(MakeGroundPlane("g", std::numeric_limits<double>::infinity(), 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
