#pragma once
// Eq. (10) summed over planes: x_dot_r = x_dot_xi + sum_i sigma_i n_i, with its derivatives
//   x_ddot_r = x_ddot_xi + sum_i sigma_dot_i n_i,   x_r^(3) = x_xi^(3) + sum_i sigma_ddot_i n_i.
// The normals are constant between plane updates (docs/ARCHITECTURE.md), so no n_dot terms appear.

#include <vector>

#include <Eigen/Core>

#include "control/sigma_filter.h"

namespace hoverguard {

// A velocity reference and the two derivatives that Proposition 1's assumption i) requires.
struct VelocityReference {
  Eigen::Vector3d xdot = Eigen::Vector3d::Zero();   // [m/s]
  Eigen::Vector3d xddot = Eigen::Vector3d::Zero();  // [m/s^2]
  Eigen::Vector3d x3 = Eigen::Vector3d::Zero();     // [m/s^3] third derivative of position
};

// One plane's contribution: its normal (inertial frame) and its sigma with derivatives.
struct AvoidanceTerm {
  Eigen::Vector3d n_I = Eigen::Vector3d::UnitX();
  SigmaOutput sigma;
};

VelocityReference ModifyReference(const VelocityReference& joystick,
                                  const std::vector<AvoidanceTerm>& terms);

// Eq. (9): eta = -<x_dot_xi, n0>, positive when the pilot pushes toward the obstacle.
inline double Eta(const Eigen::Vector3d& xdot_xi, const Eigen::Vector3d& n_I) {
  return -xdot_xi.dot(n_I);
}

}  // namespace hoverguard
