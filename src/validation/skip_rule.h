#pragma once
// When a ground-truth collision check of one dynamics step may be skipped, and the bound on the
// vehicle's acceleration that makes a step's swept check hold for its true path.
//
// Skip rule (exact, no speed or acceleration assumption): a clearance query at p_q proved the
// vehicle's bounding sphere (radius BoundingRadius(), any attitude) at least c away from every
// obstacle: the distance to the world is >= c + BoundingRadius() at p_q. The distance to a set
// is 1-Lipschitz, so at any x it is >= c + BoundingRadius() - |x - p_q|: the bounding sphere is
// clear at every x with |x - p_q| < c. That ball is convex, so a step whose path lies within
// `deviation` of its chord p0 -> p1 is clear when max(|p0 - p_q|, |p1 - p_q|) + deviation < c;
// at equality contact is possible. Obstacles are static. The same bound, c - |x - p_q|, is the
// lower bound of the clearance at x that the monitor compares with its smallest measured one.
//
// Acceleration bound, from the model (rigid_body_dynamics.h, external_force.h): in the inertial
// frame  m x_ddot = -T b3 + m g e3 + D,  D = -1/2 rho C_D A |v_a| v_a - k_ram (v_a - <v_a, b3> b3),
// v_a = x_dot - wind, the wind constant, T the thrust held over the step (ActuatorInput; with
// limits off it is whatever the controller asked, unclamped). So
//   |x_ddot| <= |T| / m + g + (1/2 rho C_D A |v_a|^2 + k_ram |v_a|) / m.                      (a)
// Drag never speeds up the air-relative motion: <v_a, D> = -1/2 rho C_D A |v_a|^3 - k_ram
// |v_a - <v_a, b3> b3|^2 <= 0, and v_a_dot = x_ddot, so d|v_a|/dt <= |T| / m + g and over a
// step of length dt starting at air speed V0
//   |v_a(t)| <= V = V0 + (|T| / m + g) dt,                                                      (b)
// which, put in (a), bounds |x_ddot| over the whole step, whatever the thrust, wind and speed.
// A path x(t) with |x_ddot| <= A leaves the chord between its end points by at most
// A dt^2 / 8 (the linear interpolation error of a C^2 curve). The simulator's RK4 step matches
// the continuous path to its local error (O(dt^5), far below this margin at 1 kHz).
//
// Rotation bound, from eq. (4): I w_dot = -[w]x I w + Gamma, Gamma the torque held over the
// step. The gyroscopic term does no work (w . (w x I w) = 0), so the rotational energy
// E = 1/2 w^T I w obeys dE/dt = w . Gamma <= |w| |Gamma|, and |w| <= sqrt(2 E / I_min), I_min the
// smallest principal inertia. Hence d sqrt(E)/dt <= |Gamma| / sqrt(2 I_min) and over the step
//   |w(t)| <= sqrt(2 E_0 / I_min) + |Gamma| t / I_min,                                          (c)
// and the body turns by at most the integral of (c) over [0, dt]:
//   theta <= sqrt(2 E_0 / I_min) dt + |Gamma| dt^2 / (2 I_min).                                 (d)
// Every body-fixed axis stays within the angle theta of its direction at either end of the step.

#include <Eigen/Core>

namespace hoverguard {

// What bounds the centre's acceleration: VehicleParams' mass, gravity and aero terms.
struct AccelerationBoundModel {
  double mass = 1.0;              // [kg] > 0
  double gravity = 9.81;          // [m/s^2] >= 0
  double body_drag = 0.0;         // [kg/m] >= 0: 1/2 rho C_D A
  double ram_drag = 0.0;          // [N s/m] >= 0: k_ram
  void Validate(const char* path = "acceleration_bound") const;
};

// (a) with (b): a bound of |x_ddot| over a step of length dt [s] (>= 0) with thrust [N] held
// (any sign, any size) and air speed |x_dot - wind| = air_speed_start [m/s] (>= 0) at its start.
// Throws std::invalid_argument for a negative or non-finite argument, naming it.
double StepAccelerationBound(const AccelerationBoundModel& model, double thrust, double air_speed_start,
                             double dt);

// (d): a bound of the angle [rad] the body turns through over a step of length dt [s] (>= 0),
// from its angular velocity w0_B [rad/s] at the start, the torque torque_B [N m] held over the
// step and the principal inertias inertia_diagonal [kg m^2] (> 0). Throws
// std::invalid_argument for a non-finite or out-of-range argument, naming it.
double StepRotationBound(const Eigen::Vector3d& inertia_diagonal, const Eigen::Vector3d& w0_B,
                         const Eigen::Vector3d& torque_B, double dt);

// A dt^2 / 8 [m]: how far a path with |x_ddot| <= A leaves its chord over a step of length dt.
double ChordDeviation(double acceleration_bound, double dt);

// True when the bounding sphere cannot touch an obstacle during a step whose path lies within
// `deviation` [m] of the chord p0 -> p1: max(|p0 - p_q|, |p1 - p_q|) + deviation < proof_clearance,
// proof_clearance [m] proved at p_q (see above). False for a NaN or non-positive clearance;
// +inf (nothing anywhere) skips every step.
bool CanSkipStep(double proof_clearance, const Eigen::Vector3d& p_q, const Eigen::Vector3d& p0,
                 const Eigen::Vector3d& p1, double deviation);

// The lower bound of the bounding sphere's clearance at x from a proof at p_q:
// proof_clearance - |x - p_q|.
double ClearanceLowerBound(double proof_clearance, const Eigen::Vector3d& p_q, const Eigen::Vector3d& x);

}  // namespace hoverguard
