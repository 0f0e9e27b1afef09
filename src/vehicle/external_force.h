#pragma once
// F_e of eq. (2), in the inertial frame: gravity m g e3 plus aerodynamic drag of the
// air-relative velocity v_a = x_dot - wind (models and parameters: vehicle_params.h).
// The aerodynamic torque Gamma_e of (4) is taken as zero (assumed).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

Eigen::Vector3d ExternalForce(const VehicleParams& vehicle, const Eigen::Quaterniond& q_IB,
                              const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& wind_I);

}  // namespace hoverguard

namespace hoverguard {

// dF_e/dt for a constant wind, from the body rate and the acceleration x_ddot: the exact
// derivative of ExternalForce(), used when the controller is given the true F_e.
Eigen::Vector3d ExternalForceRate(const VehicleParams& vehicle, const Eigen::Quaterniond& q_IB,
                                  const Eigen::Vector3d& w_B, const Eigen::Vector3d& xdot_I,
                                  const Eigen::Vector3d& xddot_I, const Eigen::Vector3d& wind_I);

}  // namespace hoverguard
