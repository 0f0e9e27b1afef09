#pragma once
// Georeferenced test worlds: one small scene (a wall, a box corner, trunks on the ground) that the
// far-from-origin tests build at the origin and translated by 1e4, 1e6 and 1e7 m, to check that
// the lidar, the map and the planes give the same results there (docs/ARCHITECTURE.md: georeferenced worlds
// sit 1e4..1e7 m from the origin).

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/world/primitives.h"
#include "src/world/world_model.h"

namespace hoverguard::testing {

// NED offsets like UTM coordinates (north, east, altitude up = -z), multiples of 100 m.
inline std::vector<Eigen::Vector3d> FarOffsets() {
  return {Eigen::Vector3d(1e4, 5e3, -300.0), Eigen::Vector3d(1e6, -4e5, -300.0),
          Eigen::Vector3d(1e7, 6e6, -2000.0)};
}

// Every vertex and pose moved by `offset` (in double: the geometry relative to any of its points
// is the same to ~1e-16 x |offset|).
inline WorldModel Translated(WorldModel world, const Eigen::Vector3d& offset) {
  for (WorldObject& object : world.objects) {
    for (Eigen::Vector3d& v : object.mesh.vertices_I) v += offset;
    object.pose_IO.pretranslate(offset);
  }
  world.source += " translated";
  return world;
}

inline Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

// Around the origin, NED (z down, the ground at z = 0): a wall 6 m north (x = 6..6.4, y -8..8,
// 6 m high), a 4 x 4 x 6 m block to the south-east whose vertical edge points at the origin from
// 5 m, three trunks (r 0.2-0.3 m) to the west, and a 60 m ground square.
inline WorldModel FarTestScene() {
  WorldModel world;
  world.source = "far_world test scene";
  world.objects.push_back(MakeGroundPlane("ground", 0.0, 60.0));
  world.objects.push_back(MakeBox("wall", PoseAt({6.2, 0.0, -3.0}), {0.4, 16.0, 6.0}));
  const double half_diagonal = 2.0 * std::sqrt(2.0);
  const Eigen::Vector3d corner_dir = Eigen::Vector3d(-1.0, 1.0, 0.0).normalized();
  world.objects.push_back(MakeBox("block", PoseAt(Eigen::Vector3d(0, 0, -3) +
                                                      (5.0 + half_diagonal) * corner_dir),
                                  {4.0, 4.0, 6.0}));
  const double radii[3] = {0.2, 0.25, 0.3};
  const Eigen::Vector3d trunks[3] = {{-4.0, -3.0, -4.0}, {-5.5, 1.0, -4.0}, {-3.0, -6.0, -4.0}};
  for (int k = 0; k < 3; ++k) {
    world.objects.push_back(MakeCylinder("trunk/" + std::to_string(k), PoseAt(trunks[k]), radii[k], 8.0));
  }
  for (std::size_t k = 0; k < world.objects.size(); ++k) world.objects[k].id = static_cast<int>(k);
  return world;
}

}  // namespace hoverguard::testing
