#pragma once
// Which planes describe the same surface. A perception may give one wall as many planes: the
// oracle one per coplanar piece of a split mesh, the lidar one per patch. Eq. (10) sums
// sigma_i n_i over planes, so a wall given k times would be pushed against k times (the
// avoidance issue measured |sum sigma n| up to 15 m/s from one wall given 40-55 times). Planes
// whose normals are within angle_deg and whose distances from the vehicle differ by at most
// offset are one surface, and count once (MultiPlaneAvoidance::UpdatePlanes).
//
// The offsets are compared as distances from the vehicle, d_i(p) = <p, n_i> - c_i, not as c_i:
// two planes a few thousandths of a degree apart have c_i that differ by |p| sin(angle), which is
// metres in georeferenced coordinates (10^4..10^7 m from the origin).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/plane.h"

namespace hoverguard {

struct PlaneMergeParams {
  bool enabled = true;
  double angle_deg = 5.0;  // [deg] in [0, 90]: normals within this angle ...
  double offset = 0.1;     // [m] >= 0: ... and distances from the vehicle within this: one surface
  void Validate(const std::string& path) const;
};

// True when a and b are one surface seen from p_I by the criterion above (false when disabled).
bool SameSurface(const PlaneMergeParams& params, const Plane& a, const Plane& b,
                 const Eigen::Vector3d& p_I);

// The planes grouped into surfaces: each group lists indices into `planes`, its first entry the
// group's representative (its nearest member, d(p) smallest, ties by smaller id). Planes are taken
// by increasing (d(p), id) and each joins the first group whose representative it matches
// (SameSurface), else starts a group; groups are ordered by their representative. The result
// does not depend on the order of `planes`. Disabled: one group per plane.
std::vector<std::vector<int>> GroupSurfaces(const PlaneMergeParams& params,
                                            const std::vector<Plane>& planes,
                                            const Eigen::Vector3d& p_I);

}  // namespace hoverguard
