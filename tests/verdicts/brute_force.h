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
  for (const WorldObject& object : world.objects) {
    const auto& v = object.mesh.vertices_I;
    for (const Eigen::Vector3i& t : object.mesh.triangles) {
      const Eigen::Vector3d& a = v[t[0]];
      const Eigen::Vector3d& b = v[t[1]];
      const Eigen::Vector3d& c = v[t[2]];
      if (!((b - a).cross(c - a).norm() > 0.0)) continue;  // degenerate: no surface
      const TriangleClosestPoint q = ClosestPointOnTriangle(p_I, a, b, c);
      const double d = std::sqrt(q.squared_distance);
      if (d < best.distance) best = {d, object.id, q.point};
    }
  }
  return best;
}

}  // namespace hoverguard::verdicts
