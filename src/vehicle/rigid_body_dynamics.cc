#include "src/vehicle/rigid_body_dynamics.h"

#include <algorithm>
#include <cmath>

#include "src/vehicle/external_force.h"

namespace hoverguard {
namespace {

RigidBodyState Advance(const RigidBodyState& s, const Eigen::Vector3d& p_dot,
                       const Eigen::Vector3d& v_dot, const Eigen::Vector4d& q_dot,
                       const Eigen::Vector3d& w_dot, double h) {
  RigidBodyState out;
  out.p_I = s.p_I + h * p_dot;
  out.v_B = s.v_B + h * v_dot;
  out.q_IB.coeffs() = s.q_IB.coeffs() + h * q_dot;
  out.q_IB.normalize();
  out.w_B = s.w_B + h * w_dot;
  return out;
}

}  // namespace

RigidBodyDynamics::RigidBodyDynamics(const VehicleParams& params) : params_(params) {
  params_.Validate("vehicle");
}

Eigen::Vector3d RigidBodyDynamics::AccelerationInertial(const RigidBodyState& s,
                                                        const ActuatorInput& u,
                                                        const Eigen::Vector3d& wind_I) const {
  const Eigen::Vector3d F_e = ExternalForce(params_, s.q_IB, s.VelocityInertial(), wind_I);
  return (-u.thrust * (s.q_IB * Eigen::Vector3d::UnitZ()) + F_e) / params_.mass;
}

RigidBodyDynamics::Derivative RigidBodyDynamics::Evaluate(const RigidBodyState& s,
                                                          const ActuatorInput& u,
                                                          const Eigen::Vector3d& wind_I) const {
  Derivative d;
  d.p_dot = s.VelocityInertial();                                             // (1), once
  const Eigen::Vector3d F_e = ExternalForce(params_, s.q_IB, d.p_dot, wind_I);
  const Eigen::Vector3d& I = params_.inertia_diagonal;
  d.v_dot = -s.w_B.cross(s.v_B) +
            (-u.thrust * Eigen::Vector3d::UnitZ() + s.q_IB.conjugate() * F_e) / params_.mass;  // (2)
  const Eigen::Quaterniond w_quat(0.0, s.w_B.x(), s.w_B.y(), s.w_B.z());
  d.q_dot = 0.5 * (s.q_IB * w_quat).coeffs();                                 // (3)
  d.w_dot = (-s.w_B.cross(I.cwiseProduct(s.w_B)) + u.torque_B).cwiseQuotient(I);  // (4)
  return d;
}

RigidBodyState RigidBodyDynamics::Step(const RigidBodyState& s, const ActuatorInput& u,
                                       const Eigen::Vector3d& wind_I, double dt) const {
  const Derivative k1 = Evaluate(s, u, wind_I);
  const Derivative k2 = Evaluate(Advance(s, k1.p_dot, k1.v_dot, k1.q_dot, k1.w_dot, dt / 2), u, wind_I);
  const Derivative k3 = Evaluate(Advance(s, k2.p_dot, k2.v_dot, k2.q_dot, k2.w_dot, dt / 2), u, wind_I);
  const Derivative k4 = Evaluate(Advance(s, k3.p_dot, k3.v_dot, k3.q_dot, k3.w_dot, dt), u, wind_I);
  auto blend = [](const auto& a, const auto& b, const auto& c, const auto& d) {
    return ((a + 2.0 * b + 2.0 * c + d) / 6.0).eval();
  };
  return Advance(s, blend(k1.p_dot, k2.p_dot, k3.p_dot, k4.p_dot),
                 blend(k1.v_dot, k2.v_dot, k3.v_dot, k4.v_dot),
                 blend(k1.q_dot, k2.q_dot, k3.q_dot, k4.q_dot),
                 blend(k1.w_dot, k2.w_dot, k3.w_dot, k4.w_dot), dt);
}

Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace hoverguard
