#pragma once
// The reference every verdict is checked against: the exact distance from a point to every
// triangle of the world, one by one (no BVH, no broadphase, no pseudonormals, no inside test).

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "src/validation/point_triangle.h"
#include "src/world/world_model.h"

namespace hoverguard::verdicts {

struct BruteForceNearest {
  double distance = std::numeric_limits<double>::infinity();  // [m] to the nearest surface
  int object_id = -1;
  Eigen::Vector3d point_I = Eigen::Vector3d::Zero();  // the nearest surface point
};

inline BruteForceNearest NearestSurface(const WorldModel& world, const Eigen::Vector3d& p_I) {
  BruteForceNearest best;
  double best2 = std::numeric_limits<double>::infinity();
  for (const WorldObject& object : world.objects) {
    const auto& v = object.mesh.vertices_I;
    for (const Eigen::Vector3i& t : object.mesh.triangles) {
      const Eigen::Vector3d& a = v[t[0]];
      const Eigen::Vector3d& b = v[t[1]];
      const Eigen::Vector3d& c = v[t[2]];
      // The triangle's bounding box is no nearer than the triangle: skip it when already farther
      // than the best (exact; only what is computed is saved).
      const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
      if ((p_I - p_I.cwiseMax(lo).cwiseMin(hi)).squaredNorm() >= best2) continue;
      if (!((b - a).cross(c - a).norm() > 0.0)) continue;  // degenerate: no surface
      const TriangleClosestPoint q = ClosestPointOnTriangle(p_I, a, b, c);
      if (q.squared_distance < best2) {
        best2 = q.squared_distance;
        best = {std::sqrt(q.squared_distance), object.id, q.point};
      }
    }
  }
  return best;
}

// The depth z of the highest surface above or below (x, y) among the world's triangles whose
// footprint covers it (NED: the smallest z), or +inf where none does: a terrain's height.
inline double SurfaceDepthAt(const WorldModel& world, double x, double y) {
  double z_min = std::numeric_limits<double>::infinity();
  for (const WorldObject& object : world.objects) {
    const auto& v = object.mesh.vertices_I;
    for (const Eigen::Vector3i& t : object.mesh.triangles) {
      const Eigen::Vector3d &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
      const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (det == 0.0) continue;  // vertical or degenerate: no footprint
      const double u = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
      const double w = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
      if (u < 0.0 || w < 0.0 || u + w > 1.0) continue;
      z_min = std::min(z_min, a.z() + u * (b.z() - a.z()) + w * (c.z() - a.z()));
    }
  }
  return z_min;
}

}  // namespace hoverguard::verdicts
