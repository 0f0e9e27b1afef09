#include "src/world/world_model.h"

namespace hoverguard {

std::size_t TriangleMesh::DropDegenerateTriangles(double min_area) {
  std::size_t kept = 0;
  const int n = static_cast<int>(vertices_I.size());
  for (const Eigen::Vector3i& t : triangles) {
    const bool indices_valid = t.minCoeff() >= 0 && t.maxCoeff() < n;
    const bool distinct = t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
    if (!indices_valid || !distinct) continue;
    const Eigen::Vector3d& a = vertices_I[t[0]];
    const double area = 0.5 * (vertices_I[t[1]] - a).cross(vertices_I[t[2]] - a).norm();
    if (!(area >= min_area)) continue;  // also drops NaN areas
    triangles[kept++] = t;
  }
  const std::size_t dropped = triangles.size() - kept;
  triangles.resize(kept);
  return dropped;
}

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) box.extend(vertices_I[t[k]]);
  }
  return box;
}

const char* ObjectKindName(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kMesh: return "mesh";
    case ObjectKind::kBox: return "box";
    case ObjectKind::kCylinder: return "cylinder";
    case ObjectKind::kSphere: return "sphere";
    case ObjectKind::kGroundPlane: return "ground";
    case ObjectKind::kHeightfield: return "heightfield";
  }
  return "unknown";
}

std::size_t WorldModel::TriangleCount() const {
  std::size_t count = 0;
  for (const WorldObject& object : objects) count += object.mesh.triangles.size();
  return count;
}

Eigen::AlignedBox3d WorldModel::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const WorldObject& object : objects) box.extend(object.mesh.Bounds());
  return box;
}

}  // namespace hoverguard
