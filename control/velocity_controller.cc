#include "control/velocity_controller.h"

#include <algorithm>
#include <cmath>

#include "control/parameter_checks.h"

namespace hoverguard {

void VelocityControllerParams::Validate(const std::string& path) const {
  RequirePositive(path + ".mass", mass);
  RequirePositive(path + ".k1", k1);
  RequirePositive(path + ".k2", k2);
  RequirePositive(path + ".k3", k3);
  RequirePositive(path + ".alpha", alpha);
  RequirePositive(path + ".beta", beta);
  RequireFinite(path + ".omega_d3", omega_d3);
  RequirePositive(path + ".gamma_min", gamma_min);
  RequireInRange(path + ".attitude_floor", attitude_floor, 1e-12, 1.0);
}

VelocityController::VelocityController(const VelocityControllerParams& params) : params_(params) {
  params_.Validate("controller");
}

double VelocityController::H(double s) const {
  const double b = params_.beta, a = params_.alpha;
  return b / std::sqrt(1.0 + b * b * s / (a * a));
}

double VelocityController::HPrime(double s) const {
  const double b = params_.beta, a = params_.alpha;
  const double q = 1.0 + b * b * s / (a * a);
  return -0.5 * b * (b * b / (a * a)) / (q * std::sqrt(q));
}

VelocityControllerOutput VelocityController::Compute(const VelocityControllerState& state,
                                                     const VelocityControllerInput& in) const {
  const double m = params_.mass;
  const Eigen::Matrix3d R = in.q_IB.toRotationMatrix();
  const VelocityReference& ref = in.reference;
  VelocityControllerOutput out;

  // Integral term of (6) and its exact derivative.
  const Eigen::Vector3d& I_v = state.I_v;
  out.I_v_dot = in.xdot_I - ref.xdot;
  const double s = I_v.squaredNorm();
  const Eigen::Vector3d integral_term = H(s) * I_v;
  const Eigen::Vector3d integral_rate =
      H(s) * out.I_v_dot + 2.0 * HPrime(s) * I_v.dot(out.I_v_dot) * I_v;

  // Eq. (6) and its derivative.
  Eigen::Vector3d gamma = in.F_e_I / m - ref.xddot + integral_term;
  const Eigen::Vector3d gamma_dot = in.F_e_dot_I / m - ref.x3 + integral_rate;

  // Guard of assumption ii).
  double gamma_norm = gamma.norm();
  if (gamma_norm < params_.gamma_min) {
    out.gamma_guard_active = true;
    const Eigen::Vector3d direction =
        gamma_norm > 1e-12 ? Eigen::Vector3d(gamma / gamma_norm) : Eigen::Vector3d(R.col(2));
    gamma = params_.gamma_min * direction;
    gamma_norm = params_.gamma_min;
  }
  const Eigen::Vector3d gamma_bar = R.transpose() * gamma;  // (7)
  const Eigen::Vector3d v_tilde = R.transpose() * (in.xdot_I - ref.xdot);  // v~ = R^T x~

  double denominator_root = gamma_norm + gamma_bar.z();
  const double floor = params_.attitude_floor * gamma_norm;
  if (denominator_root < floor) {
    out.attitude_guard_active = true;
    denominator_root = floor;
  }
  const double attitude_gain = params_.k3 * gamma_norm / (denominator_root * denominator_root);
  const double inv_gamma2 = 1.0 / (gamma_norm * gamma_norm);

  // Eq. (8).
  out.thrust = m * (gamma_bar.z() + gamma_norm * params_.k1 * v_tilde.z());
  out.omega_d_B.x() = -gamma_norm * params_.k2 * v_tilde.y() - attitude_gain * gamma_bar.y() -
                      inv_gamma2 * gamma.dot(R.col(0).cross(gamma_dot));
  out.omega_d_B.y() = gamma_norm * params_.k2 * v_tilde.x() + attitude_gain * gamma_bar.x() -
                      inv_gamma2 * gamma.dot(R.col(1).cross(gamma_dot));
  out.omega_d_B.z() = params_.omega_d3;

  out.gamma_I = gamma;
  out.gamma_dot_I = gamma_dot;
  out.theta_tilde = std::acos(std::clamp(gamma_bar.z() / gamma_norm, -1.0, 1.0));
  return out;
}

}  // namespace hoverguard
