#include "src/world/world_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

TEST(TriangleMesh, DropsDegenerateAndInvalidTriangles) {
  TriangleMesh mesh;
  mesh.vertices_I = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {0, 0, std::nan("")}};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 0, 2}, {0, 1, 7}, {0, 1, 4}, {2, 1, 0}};
  // collinear, repeated index, out of range, NaN vertex
  EXPECT_EQ(mesh.DropDegenerateTriangles(), 4u);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(2, 1, 0));
}

TEST(WorldModel, CountsTrianglesAndBoundsAllObjects) {
  WorldModel world;
  WorldObject a, b;
  a.mesh.vertices_I = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.mesh.triangles = {{0, 1, 2}};
  b.mesh.vertices_I = {{-3, 5, -2}, {-3, 6, -2}, {-3, 5, 4}, {100, 100, 100}};
  b.mesh.triangles = {{0, 1, 2}, {2, 1, 0}};  // vertex 3 unreferenced: not in the bounds
  world.objects = {a, b};
  EXPECT_EQ(world.TriangleCount(), 3u);
  const Eigen::AlignedBox3d box = world.Bounds();
  EXPECT_EQ(box.min(), Eigen::Vector3d(-3, 0, -2));
  EXPECT_EQ(box.max(), Eigen::Vector3d(1, 6, 4));
  EXPECT_STREQ(ObjectKindName(ObjectKind::kGroundPlane), "ground");
}

}  // namespace
}  // namespace hoverguard
