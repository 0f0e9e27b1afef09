#pragma once
// A bound on what the avoidance may command: hoverguard's addition (the paper has none). In eq.
// (10) x_dot_r = x_dot_xi + sum_i sigma_i n_i, and chi of eq. (18) grows as 1/d, so nothing in the
// paper bounds sigma or x_dot_r: one spurious plane 1 cm away asks thousands of m/s, and the tilt
// that the controller (8) then asks to follow x_ddot_r has nothing to do with what the vehicle can
// fly. Here the reference given to (8) is saturated, smoothly so that x_dot_r, x_ddot_r and
// x_r^(3) stay consistent (Proposition 1's assumption i) needs all three):
//
//  1. speed:  x_dot_r = S_v(u), u the raw x_dot_r of eq. (10), S_v the radial map
//             S(u) = s(|u|) u / |u| with s(x) = x for x <= k L, and
//             s(x) = k L + (1 - k) L tanh((x - k L) / ((1 - k) L)) beyond (k = knee, L = max_speed):
//             C^2 at the knee (s' = 1, s'' = 0 there), |S(u)| <= L (up to rounding). x_ddot_r
//             and x_r^(3) are its exact chain-rule derivatives d/dt S_v(u), d^2/dt^2 S_v(u).
//  2. acceleration: x_ddot_r = S_a(d/dt S_v(u)) with the same map at L = max_accel, and
//             x_r^(3) = its exact derivative J_{S_a} d^2/dt^2 S_v(u). While S_a is active
//             (|x_ddot_r| > knee max_accel) the feedforward x_ddot_r is not the derivative of
//             x_dot_r any more: it is what the vehicle can follow, and (8)'s bounded feedback closes
//             the rest. Below the knee of both maps the reference is unchanged, bit for bit.
//
// Defaults in missions (ResolveReferenceBound, src/mission/mission_config.h): max_accel the largest
// horizontal acceleration at full thrust holding altitude, sqrt((T_max/m)^2 - g^2) (so the tilt
// asked by the feedforward is at most acos(m g / T_max)), and max_speed the speed from which that
// acceleration stops the vehicle within the sensing range R, sqrt(2 max_accel R).

#include <limits>
#include <string>

#include <Eigen/Core>

#include "control/reference_modification.h"

namespace hoverguard {

struct ReferenceBoundParams {
  double max_speed = std::numeric_limits<double>::infinity();  // [m/s] > 0 (inf: no bound)
  double max_accel = std::numeric_limits<double>::infinity();  // [m/s^2] > 0 (inf: no bound)
  double knee = 0.7;  // [-] in (0, 1): the maps are the identity below knee times the bound
  void Validate(const std::string& path) const;
};

struct BoundedReference {
  VelocityReference reference;
  bool speed_bounded = false;  // |u| was above knee max_speed: x_dot_r is S_v(u), not u
  bool accel_bounded = false;  // the acceleration map was active
};

// The radial map S of the header and its derivatives along a trajectory u(t): y = S(u),
// y_dot = d/dt S(u(t)), y_ddot = d^2/dt^2 S(u(t)), from u, u_dot, u_ddot. `active` is |u| > knee
// limit (otherwise y = u, y_dot = u_dot, y_ddot = u_ddot exactly). limit = inf: the identity.
struct SaturatedVector {
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  Eigen::Vector3d y_dot = Eigen::Vector3d::Zero();
  Eigen::Vector3d y_ddot = Eigen::Vector3d::Zero();
  bool active = false;
};
SaturatedVector SaturateRadially(double limit, double knee, const Eigen::Vector3d& u,
                                 const Eigen::Vector3d& u_dot, const Eigen::Vector3d& u_ddot);

// Steps 1 and 2 of the header on the raw reference (x_dot, x_ddot, x3).
BoundedReference BoundReference(const ReferenceBoundParams& params, const VelocityReference& raw);

}  // namespace hoverguard
