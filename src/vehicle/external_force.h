#pragma once
// F_e of eq. (2), in the inertial frame: gravity m g e3 plus aerodynamic drag of the
// air-relative velocity v_a = x_dot - wind (models and parameters: vehicle_params.h).
// The aerodynamic torque Gamma_e of (4) is taken as zero (assumed).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

// Inline: RK4 evaluates it at every stage (rigid_body_dynamics.h), 4000 times a simulated second.
inline Eigen::Vector3d ExternalForce(const VehicleParams& vehicle, const Eigen::Quaterniond& q_IB,
                                     const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& wind_I) {
  const AerodynamicParams& aero = vehicle.aero;
  const Eigen::Vector3d gravity = vehicle.mass * vehicle.gravity * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d v_air = xdot_I - wind_I;
  const Eigen::Vector3d b3 = q_IB * Eigen::Vector3d::UnitZ();  // duct axis
  const Eigen::Vector3d body_drag = -0.5 * aero.air_density * aero.drag_area * v_air.norm() * v_air;
  const Eigen::Vector3d ram_drag = -aero.ram_drag * (v_air - v_air.dot(b3) * b3);
  return gravity + body_drag + ram_drag;
}

}  // namespace hoverguard

namespace hoverguard {

// dF_e/dt for a constant wind, from the body rate and the acceleration x_ddot: the exact
// derivative of ExternalForce(), used when the controller is given the true F_e.
Eigen::Vector3d ExternalForceRate(const VehicleParams& vehicle, const Eigen::Quaterniond& q_IB,
                                  const Eigen::Vector3d& w_B, const Eigen::Vector3d& xdot_I,
                                  const Eigen::Vector3d& xddot_I, const Eigen::Vector3d& wind_I);

}  // namespace hoverguard
