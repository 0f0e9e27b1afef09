#pragma once
// Proposition 1: the thrust-direction velocity controller, eq. (8), with gamma from (6)-(7).
//
//   gamma     = F_e/m - x_ddot_r + h(|I_v|^2) I_v                        (6)
//   gamma_bar = R^T gamma                                                 (7)
//   T   = m (gamma_bar_3 + |gamma| k1 v~_3)       (the paper prints Gamma; it is the thrust)
//   w_1 = -|gamma| k2 v~_2 - k3 |gamma| gamma_bar_2 / (|gamma| + gamma_bar_3)^2
//         - gamma^T S(R e1) gamma_dot / |gamma|^2
//   w_2 =  |gamma| k2 v~_1 + k3 |gamma| gamma_bar_1 / (|gamma| + gamma_bar_3)^2
//         - gamma^T S(R e2) gamma_dot / |gamma|^2                         (8)
//   w_3 = omega_d3
// with v~ = v - R^T x_dot_r, I_v_dot = x_dot - x_dot_r, h(s) = beta / sqrt(1 + beta^2 s / alpha^2)
// (Section V), and gamma_dot computed exactly:
//   gamma_dot = F_e_dot/m - x_r^(3) + h(|I_v|^2) I_v_dot + 2 h'(|I_v|^2) (I_v . I_v_dot) I_v.
// S(a) b = a x b, so gamma^T S(a) gamma_dot = gamma . (a x gamma_dot).
//
// Frames: NED inertial frame I, body frame B with thrust along -e3 of B (docs/ARCHITECTURE.md).
//
// Guard for assumption ii) (gamma != 0): when |gamma| < gamma_min the controller uses
// gamma_min along gamma's direction (along R e3, the current thrust axis, if |gamma| is 0),
// and the singular denominator (|gamma| + gamma_bar_3)^2 of an inverted vehicle
// (theta~ -> pi) is floored at (attitude_floor |gamma|)^2. Both are reported in the output;
// the command stays finite.

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "control/reference_modification.h"

namespace hoverguard {

struct VelocityControllerParams {
  double mass = 2.5;    // [kg] > 0, the controller's model of m
  double k1 = 0.306;    // [-] > 0, Section V
  double k2 = 0.078;    // [-] > 0
  double k3 = 10.0;     // [-] > 0
  double alpha = 6.0;   // [m/s^2] > 0, bound of |h(s^2) s|
  double beta = 2.0;    // [1/s] > 0, bound of d/ds (h(s^2) s)
  double omega_d3 = 0.0;  // [rad/s] desired yaw rate, finite
  double gamma_min = 0.5;       // [m/s^2] > 0, guard of assumption ii)
  double attitude_floor = 1e-3; // [-] in (0, 1], guard of the theta~ = pi singularity
  void Validate(const std::string& path) const;
};

// The controller's only state: the integral I_v of eq. (6), I_v_dot = x_dot - x_dot_r.
struct VelocityControllerState {
  Eigen::Vector3d I_v = Eigen::Vector3d::Zero();  // [m], I_v(0) = I_0
};

struct VelocityControllerInput {
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();  // attitude R (body to inertial)
  Eigen::Vector3d xdot_I = Eigen::Vector3d::Zero();          // measured velocity [m/s]
  Eigen::Vector3d F_e_I = Eigen::Vector3d::Zero();           // external force estimate [N]
  Eigen::Vector3d F_e_dot_I = Eigen::Vector3d::Zero();       // its time derivative [N/s]
  VelocityReference reference;                               // x_dot_r, x_ddot_r, x_r^(3)
};

struct VelocityControllerOutput {
  double thrust = 0.0;                                  // T [N]
  Eigen::Vector3d omega_d_B = Eigen::Vector3d::Zero();  // desired angular velocity [rad/s]
  Eigen::Vector3d gamma_I = Eigen::Vector3d::Zero();    // gamma of (6), after the guard
  Eigen::Vector3d gamma_dot_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d I_v_dot = Eigen::Vector3d::Zero();    // x_dot - x_dot_r, for the integrator
  double theta_tilde = 0.0;         // [rad] angle between e3 and gamma_bar
  bool gamma_guard_active = false;  // |gamma| < gamma_min
  bool attitude_guard_active = false;
};

class VelocityController {
 public:
  explicit VelocityController(const VelocityControllerParams& params);  // path "controller"

  VelocityControllerOutput Compute(const VelocityControllerState& state,
                                   const VelocityControllerInput& input) const;
  // I_v <- I_v + dt (x_dot - x_dot_r).
  static VelocityControllerState Step(const VelocityControllerState& state,
                                      const VelocityControllerOutput& output, double dt) {
    return {state.I_v + dt * output.I_v_dot};
  }

  // h(s) = beta / sqrt(1 + beta^2 s / alpha^2) and its derivative dh/ds.
  double H(double s) const;
  double HPrime(double s) const;

  const VelocityControllerParams& params() const { return params_; }

 private:
  VelocityControllerParams params_;
};

}  // namespace hoverguard
