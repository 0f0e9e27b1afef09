#pragma once
// Brute-force geometry for the world tests: ray casts against every triangle, enclosed volume,
// closedness. Deliberately naive, independent of the code under test.

#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <Eigen/Core>

#include "src/world/world_model.h"

namespace hoverguard::testing {

// Möller-Trumbore; the distance along the unit ray to the first hit, or +inf.
inline double RayTriangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                          const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d s = origin - a;
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d q = s.cross(e1);
  const double v = dir.dot(q) / det;
  if (v < 0 || u + v > 1) return std::numeric_limits<double>::infinity();
  const double t = e2.dot(q) / det;
  return t >= 0 ? t : std::numeric_limits<double>::infinity();
}

inline double RayMesh(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                      const TriangleMesh& mesh) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    best = std::min(best, RayTriangle(origin, dir, mesh.vertices_I[t[0]], mesh.vertices_I[t[1]],
                                      mesh.vertices_I[t[2]]));
  }
  return best;
}

// The first hit of a ray against the whole world (+inf: a miss).
inline double RayWorld(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                       const WorldModel& world) {
  double best = std::numeric_limits<double>::infinity();
  for (const WorldObject& object : world.objects) {
    best = std::min(best, RayMesh(origin, dir.normalized(), object.mesh));
  }
  return best;
}

// Divergence theorem: (1/6) sum of a . (b x c) over outward triangles.
inline double EnclosedVolume(const TriangleMesh& mesh) {
  double volume = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    volume += mesh.vertices_I[t[0]].dot(mesh.vertices_I[t[1]].cross(mesh.vertices_I[t[2]]));
  }
  return volume / 6.0;
}

// Edges, keyed by vertex *positions* (meshes from files repeat vertices per face), that are not
// matched by exactly one reversed edge: 0 for a closed, consistently oriented surface.
inline int UnmatchedEdges(const TriangleMesh& mesh) {
  auto key = [&](int i) {
    const Eigen::Vector3d& v = mesh.vertices_I[i];
    return std::make_tuple(std::llround(v.x() * 1e6), std::llround(v.y() * 1e6),
                           std::llround(v.z() * 1e6));
  };
  using Key = decltype(key(0));
  std::map<std::pair<Key, Key>, int> directed;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{key(t[k]), key(t[(k + 1) % 3])}];
  }
  int unmatched = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++unmatched;
  }
  return unmatched;
}

}  // namespace hoverguard::testing
