#pragma once
// Braking envelope: hoverguard's addition for actuator limits (the paper has none; docs/ARCHITECTURE.md).
// With a bounded thrust the vehicle brakes at most at some a, so a fixed d* cannot stop every stick
// speed. This stick limiter keeps the speed toward each plane below the speed from which the vehicle
// still stops before the plane: after a latency tau (sensing period, latency, the reference filter's
// and the velocity loop's lag) during which it keeps its speed v, it brakes at a, covering
//   v tau + v^2 / (2 a) = d - d_stop,
// whose positive root is AllowedApproachSpeed() below. The limit acts on the stick x_dot_xi, before
// eq. (10); sigma then works within the envelope as in the paper.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/plane.h"

namespace hoverguard {

struct BrakingEnvelopeParams {
  bool enabled = true;
  double deceleration = 4.0;   // [m/s^2] > 0, a: braking deceleration the vehicle can count on
  double latency = 0.4;        // [s] >= 0, tau: sensing period + latency + reference filter and velocity loop lag
  double stop_distance = 0.6;  // [m] >= 0, d_stop: vehicle radius + margin, where the speed toward the plane must be 0
  void Validate(const std::string& path) const;
};

// Largest speed toward a plane at distance d from which the vehicle stops before d_stop:
//   v(d) = a (-tau + sqrt(tau^2 + 2 max(0, d - d_stop) / a))
// (travel v tau, then brake at a: v tau + v^2/(2a) = d - d_stop). v(d) = 0 for d <= d_stop; with
// tau = 0 it is sqrt(2 a (d - d_stop)). +inf when the envelope is disabled.
double AllowedApproachSpeed(const BrakingEnvelopeParams& p, double d);

// The braking deceleration a hover-capable vehicle can count on: the horizontal acceleration it
// reaches with thrust T_max and mass m while holding its altitude, sqrt((T_max/m)^2 - g^2), capped by
// the controller's acceleration bound alpha (the saturation of h(|I_v|^2) I_v in eq. (6)), times a
// safety factor in (0, 1]:   a = safety_factor min(sqrt((T_max/m)^2 - g^2), alpha).
// Throws std::invalid_argument naming the argument and its value on a non-positive or non-finite
// input, a safety factor outside (0, 1], or T_max/m <= g (the vehicle cannot hover).
double AvailableDeceleration(double thrust_max, double mass, double gravity, double alpha,
                             double safety_factor);

// Max stick speed that is safe for any stick direction given the sensing range R: a plane is seen at
// the latest when the vehicle's centre is at d = R from it (its surface enters the range), the worst
// case being a plane straight ahead. From v_lim the vehicle travels v_lim tau and brakes to rest at
// d_stop, so
//   v_lim = v(R) = a (-tau + sqrt(tau^2 + 2 max(0, R - d_stop) / a)).
// The sensing period must be part of tau (a plane can appear up to one scan late). +inf when
// disabled. Throws when R is not finite and > 0 (path "sensing_range").
double MaxSafeStickSpeed(const BrakingEnvelopeParams& p, double sensing_range);

struct StickLimit {
  Eigen::Vector3d stick_I = Eigen::Vector3d::Zero();
  bool limited = false;  // the stick was changed
};

// Removes from the stick the part of its approach speed eta_i = -<stick, n_i> (eq. (9)) above
// v(d_i) toward each plane (d_i = plane.Distance(p_I)) by adding (eta_i - v(d_i)) n_i, i.e. moving
// it along +n_i, away from that plane, onto the boundary eta_i = v(d_i). Planes whose normals are
// not orthogonal interact (a correction away from one plane of an acute wedge approaches the other),
// so the corrections are applied in kLimitPasses passes over all planes (projections onto the convex
// set of admissible sticks, which contains 0). If a constraint is still violated after the passes
// (in a 40 deg wedge, 8 % of random sticks, by up to 1.1 m/s), the stick's part in the span of the
// normals is scaled by the largest s in [0, 1) that satisfies every plane; the part orthogonal to
// all normals (the vertical, for walls) is kept. So on return eta_i <= v(d_i) holds for every plane
// (up to rounding). Each step is a projection onto a convex set containing 0 or such a scaling, so
// |stick'| <= |stick|: the limiter never speeds the stick up.
// A stick pointing away from or along every plane (eta_i <= v(d_i)) is returned unchanged; disabled
// returns the stick unchanged.
inline constexpr int kLimitPasses = 4;
StickLimit LimitStick(const BrakingEnvelopeParams& p, const Eigen::Vector3d& stick_I,
                      const std::vector<Plane>& planes, const Eigen::Vector3d& p_I);

}  // namespace hoverguard
