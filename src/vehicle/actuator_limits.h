#pragma once
// Saturation of the outer loop's command to what the actuators can deliver: thrust bounds and
// angular-rate bounds on the desired rate w_d (the inner loop then tracks a feasible rate).

#include <Eigen/Core>

#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

struct SaturatedCommand {
  double thrust = 0.0;
  Eigen::Vector3d omega_d_B = Eigen::Vector3d::Zero();
  bool thrust_saturated = false;
  bool rate_saturated = false;
};

// Identity when limits.enabled is false.
SaturatedCommand ApplyActuatorLimits(const ActuatorLimits& limits, double thrust,
                                     const Eigen::Vector3d& omega_d_B);

}  // namespace hoverguard
