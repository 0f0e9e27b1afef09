#include "src/vehicle/actuator_limits.h"

#include <algorithm>

namespace hoverguard {

SaturatedCommand ApplyActuatorLimits(const ActuatorLimits& limits, double thrust,
                                     const Eigen::Vector3d& omega_d_B) {
  SaturatedCommand out{thrust, omega_d_B, false, false};
  if (!limits.enabled) return out;
  out.thrust = std::clamp(thrust, limits.thrust_min, limits.thrust_max);
  out.thrust_saturated = out.thrust != thrust;
  const Eigen::Vector3d bound(limits.rate_max_roll_pitch, limits.rate_max_roll_pitch,
                              limits.rate_max_yaw);
  out.omega_d_B = omega_d_B.cwiseMax(-bound).cwiseMin(bound);
  out.rate_saturated = out.omega_d_B != omega_d_B;
  return out;
}

}  // namespace hoverguard
