#include "src/vehicle/external_force.h"

// ExternalForce is inline in the header (RK4 calls it at every stage).

namespace hoverguard {

Eigen::Vector3d ExternalForceRate(const VehicleParams& vehicle, const Eigen::Quaterniond& q_IB,
                                  const Eigen::Vector3d& w_B, const Eigen::Vector3d& xdot_I,
                                  const Eigen::Vector3d& xddot_I, const Eigen::Vector3d& wind_I) {
  const AerodynamicParams& aero = vehicle.aero;
  const Eigen::Vector3d v = xdot_I - wind_I;
  const Eigen::Vector3d& a = xddot_I;
  const Eigen::Vector3d b3 = q_IB * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d b3_dot = q_IB * w_B.cross(Eigen::Vector3d::UnitZ());  // R [w]x e3
  const double speed = v.norm();
  const Eigen::Vector3d body_rate =
      speed > 0.0 ? Eigen::Vector3d(-0.5 * aero.air_density * aero.drag_area *
                                    (speed * a + (v.dot(a) / speed) * v))
                  : Eigen::Vector3d::Zero();
  const Eigen::Vector3d ram_rate =
      -aero.ram_drag * (a - (a.dot(b3) + v.dot(b3_dot)) * b3 - v.dot(b3) * b3_dot);
  return body_rate + ram_rate;
}

}  // namespace hoverguard
