#pragma once
// Triangulated primitives in the world frame. Each keeps its analytic description in
// WorldObject::pose_IO and ::size (world_model.h). Outward-facing, counter-clockwise triangles.

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/world/world_model.h"

namespace hoverguard {

// A box of full extents `extents` centred at the origin of O.
WorldObject MakeBox(const std::string& name, const Eigen::Isometry3d& pose_IO,
                    const Eigen::Vector3d& extents);
// A closed cylinder of `radius` and `length` along O's z axis, centred at O's origin;
// `segments` facets around (>= 3). Facets are inscribed: the flat-to-true radius error is
// radius (1 - cos(pi / segments)).
WorldObject MakeCylinder(const std::string& name, const Eigen::Isometry3d& pose_IO, double radius,
                         double length, int segments = 32);
// A geodesic sphere (icosahedron subdivided `subdivisions` times, vertices on the sphere).
WorldObject MakeSphere(const std::string& name, const Eigen::Vector3d& center_I, double radius,
                       int subdivisions = 3);
// A square of side `side` centred below the origin at depth z_I = ground_z (NED: z down),
// facing up (-e3), as two triangles.
WorldObject MakeGroundPlane(const std::string& name, double ground_z, double side);

}  // namespace hoverguard
