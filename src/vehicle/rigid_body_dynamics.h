#pragma once
// Rigid-body dynamics of Section II-A, eqs. (1)-(4), in the NED frame:
//   x_dot = R v                                     (1)
//   m v_dot = -m [w]x v - T e3 + R^T F_e             (2)
//   R_dot = R [w]x                                  (3)   (as the unit quaternion q_dot = q (0, w) / 2)
//   I w_dot = -[w]x I w + Gamma + Gamma_e           (4)   (Gamma_e = 0)
// integrated with classical RK4 at a fixed step; the quaternion is renormalised after each step
// so that R stays on SO(3). F_e (external_force.h) is re-evaluated at every RK4 stage.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

struct RigidBodyState {
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();  // x: position of G in I [m]
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();  // v: velocity of G in B [m/s]
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();  // R: body to inertial
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  // w: angular velocity of B in B [rad/s]

  Eigen::Vector3d VelocityInertial() const { return q_IB * v_B; }  // x_dot = R v, eq. (1)
};

// Thrust T along -e3 of the body and torque Gamma, held over a step.
struct ActuatorInput {
  double thrust = 0.0;                               // [N]
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();  // [N m]
};

class RigidBodyDynamics {
 public:
  explicit RigidBodyDynamics(const VehicleParams& params);  // validates, path "vehicle"

  // x_ddot = (-T R e3 + F_e) / m in the inertial frame.
  Eigen::Vector3d AccelerationInertial(const RigidBodyState& state, const ActuatorInput& input,
                                       const Eigen::Vector3d& wind_I) const;
  // One RK4 step of length dt.
  RigidBodyState Step(const RigidBodyState& state, const ActuatorInput& input,
                      const Eigen::Vector3d& wind_I, double dt) const;

  const VehicleParams& params() const { return params_; }

 private:
  struct Derivative {
    Eigen::Vector3d p_dot, v_dot, w_dot;
    Eigen::Vector4d q_dot;  // (x, y, z, w) coefficients
  };
  Derivative Evaluate(const RigidBodyState& state, const ActuatorInput& input,
                      const Eigen::Vector3d& wind_I) const;

  VehicleParams params_;
};

// Roll, pitch, yaw [rad] of a body-to-inertial rotation, aerospace ZYX: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R_IB);

}  // namespace hoverguard
