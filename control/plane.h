#pragma once
// The obstacle plane exchanged between sensing and control (docs/ARCHITECTURE.md): a unit normal n_I pointing
// away from the obstacle, toward the vehicle, and an offset c so that the vehicle at p_I is at the
// signed distance d = <p_I, n_I> - c. Planes live in the inertial (NED) frame, so between two
// updates d and d_dot = <xdot_I, n_I> follow the vehicle's own motion.

#include <Eigen/Core>

namespace hoverguard {

struct Plane {
  int id = 0;                                     // stable identity across updates
  Eigen::Vector3d n_I = Eigen::Vector3d::UnitX();  // unit normal, away from the obstacle
  double c = 0.0;                                 // [m] offset: d = <p_I, n_I> - c

  double Distance(const Eigen::Vector3d& p_I) const { return p_I.dot(n_I) - c; }
  double DistanceRate(const Eigen::Vector3d& xdot_I) const { return xdot_I.dot(n_I); }
};

}  // namespace hoverguard
