#include "src/world/primitives.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <utility>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

void RequireFinitePose(const std::string& name, const Eigen::Isometry3d& pose_IO) {
  if (!pose_IO.matrix().allFinite()) {
    throw std::invalid_argument(name + ".pose: must be finite");
  }
}

// Applies pose_IO to vertices given in O.
void TransformVertices(const Eigen::Isometry3d& pose_IO, TriangleMesh& mesh) {
  for (Eigen::Vector3d& v : mesh.vertices_I) v = pose_IO * v;
}

}  // namespace

WorldObject MakeBox(const std::string& name, const Eigen::Isometry3d& pose_IO,
                    const Eigen::Vector3d& extents) {
  RequirePositive(name + ".size[0]", extents.x());
  RequirePositive(name + ".size[1]", extents.y());
  RequirePositive(name + ".size[2]", extents.z());
  RequireFinitePose(name, pose_IO);
  WorldObject object;
  object.name = name;
  object.kind = ObjectKind::kBox;
  object.pose_IO = pose_IO;
  object.size = extents;
  const Eigen::Vector3d h = 0.5 * extents;
  // Corner k has coordinate sign bit i set when (k >> i) & 1.
  for (int k = 0; k < 8; ++k) {
    object.mesh.vertices_I.emplace_back((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(),
                                        (k & 4) ? h.z() : -h.z());
  }
  // Two triangles per face, counter-clockwise seen from outside.
  object.mesh.triangles = {
      {0, 4, 6}, {0, 6, 2},  // -x
      {1, 3, 7}, {1, 7, 5},  // +x
      {0, 1, 5}, {0, 5, 4},  // -y
      {2, 6, 7}, {2, 7, 3},  // +y
      {0, 2, 3}, {0, 3, 1},  // -z
      {4, 5, 7}, {4, 7, 6},  // +z
  };
  TransformVertices(pose_IO, object.mesh);
  return object;
}

WorldObject MakeCylinder(const std::string& name, const Eigen::Isometry3d& pose_IO, double radius,
                         double length, int segments) {
  RequirePositive(name + ".radius", radius);
  RequirePositive(name + ".length", length);
  if (segments < 3) {
    throw std::invalid_argument(name + ".segments = " + std::to_string(segments) +
                                ": must be >= 3");
  }
  RequireFinitePose(name, pose_IO);
  WorldObject object;
  object.name = name;
  object.kind = ObjectKind::kCylinder;
  object.pose_IO = pose_IO;
  object.size = Eigen::Vector3d(radius, radius, length);
  TriangleMesh& mesh = object.mesh;
  const double half = 0.5 * length;
  // Vertices 2i (bottom, z = -half) and 2i + 1 (top, z = +half) on the rim; then the two cap centres.
  for (int i = 0; i < segments; ++i) {
    const double angle = 2.0 * M_PI * i / segments;
    const double x = radius * std::cos(angle), y = radius * std::sin(angle);
    mesh.vertices_I.emplace_back(x, y, -half);
    mesh.vertices_I.emplace_back(x, y, half);
  }
  const int bottom_center = 2 * segments, top_center = 2 * segments + 1;
  mesh.vertices_I.emplace_back(0, 0, -half);
  mesh.vertices_I.emplace_back(0, 0, half);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    mesh.triangles.emplace_back(b0, b1, t1);  // side, normal radially outward
    mesh.triangles.emplace_back(b0, t1, t0);
    mesh.triangles.emplace_back(top_center, t0, t1);     // top cap, normal +z
    mesh.triangles.emplace_back(bottom_center, b1, b0);  // bottom cap, normal -z
  }
  TransformVertices(pose_IO, mesh);
  return object;
}

WorldObject MakeSphere(const std::string& name, const Eigen::Vector3d& center_I, double radius,
                       int subdivisions) {
  RequirePositive(name + ".radius", radius);
  if (subdivisions < 0 || subdivisions > 8) {
    throw std::invalid_argument(name + ".subdivisions = " + std::to_string(subdivisions) +
                                ": must be in [0, 8]");
  }
  if (!center_I.allFinite()) throw std::invalid_argument(name + ".center: must be finite");
  WorldObject object;
  object.name = name;
  object.kind = ObjectKind::kSphere;
  object.pose_IO = Eigen::Isometry3d(Eigen::Translation3d(center_I));
  object.size = Eigen::Vector3d::Constant(radius);

  // Unit icosahedron, counter-clockwise from outside.
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                    {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                    {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  for (Eigen::Vector3d& x : v) x.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const int index = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(4 * f.size());
    for (const Eigen::Vector3i& t : f) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.emplace_back(t[0], ab, ca);
      next.emplace_back(t[1], bc, ab);
      next.emplace_back(t[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    f = std::move(next);
  }
  object.mesh.vertices_I.reserve(v.size());
  for (const Eigen::Vector3d& x : v) object.mesh.vertices_I.push_back(center_I + radius * x);
  object.mesh.triangles = std::move(f);
  return object;
}

WorldObject MakeGroundPlane(const std::string& name, double ground_z, double side) {
  RequireFinite(name + ".z", ground_z);
  RequirePositive(name + ".size", side);
  WorldObject object;
  object.name = name;
  object.kind = ObjectKind::kGroundPlane;
  object.pose_IO = Eigen::Isometry3d(Eigen::Translation3d(0, 0, ground_z));
  object.size = Eigen::Vector3d(side, side, 0);
  const double h = 0.5 * side;
  object.mesh.vertices_I = {{-h, -h, ground_z}, {h, -h, ground_z}, {h, h, ground_z}, {-h, h, ground_z}};
  // Seen from above (from -z in NED) these run counter-clockwise: the normal is -e3.
  object.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
  return object;
}

}  // namespace hoverguard
