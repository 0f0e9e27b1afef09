#include "src/validation/skip_rule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/parameter_checks.h"

namespace hoverguard {

void AccelerationBoundModel::Validate(const char* path) const {
  const std::string p(path);
  RequirePositive(p + ".mass", mass);
  RequireNonNegative(p + ".gravity", gravity);
  RequireNonNegative(p + ".body_drag", body_drag);
  RequireNonNegative(p + ".ram_drag", ram_drag);
}

double StepAccelerationBound(const AccelerationBoundModel& model, double thrust, double air_speed_start,
                             double dt) {
  // Called every dynamics step: the checks' messages are built only when one fails.
  if (!std::isfinite(thrust)) RequireFinite("thrust", thrust);
  if (!(std::isfinite(air_speed_start) && air_speed_start >= 0.0)) {
    RequireNonNegative("air_speed_start", air_speed_start);
  }
  if (!(std::isfinite(dt) && dt >= 0.0)) RequireNonNegative("dt", dt);
  const double propulsive = std::abs(thrust) / model.mass + model.gravity;
  const double v = air_speed_start + propulsive * dt;                          // (b)
  return propulsive + (model.body_drag * v * v + model.ram_drag * v) / model.mass;  // (a)
}

double StepRotationBound(const Eigen::Vector3d& inertia_diagonal, const Eigen::Vector3d& w0_B,
                         const Eigen::Vector3d& torque_B, double dt) {
  for (int i = 0; i < 3; ++i) RequirePositive("inertia_diagonal[" + std::to_string(i) + "]", inertia_diagonal[i]);
  if (!w0_B.allFinite()) throw std::invalid_argument("w0_B: must be finite");
  if (!torque_B.allFinite()) throw std::invalid_argument("torque_B: must be finite");
  RequireNonNegative("dt", dt);
  const double inertia_min = inertia_diagonal.minCoeff();
  const double energy = 0.5 * inertia_diagonal.dot(w0_B.cwiseAbs2());                      // E_0
  return std::sqrt(2.0 * energy / inertia_min) * dt + torque_B.norm() * dt * dt / (2.0 * inertia_min);  // (d)
}

double ChordDeviation(double acceleration_bound, double dt) {
  return acceleration_bound * dt * dt / 8.0;
}

bool CanSkipStep(double proof_clearance, const Eigen::Vector3d& p_q, const Eigen::Vector3d& p0,
                 const Eigen::Vector3d& p1, double deviation) {
  if (!(proof_clearance > 0.0)) return false;  // also NaN
  if (std::isinf(proof_clearance)) return true;
  return std::max((p0 - p_q).norm(), (p1 - p_q).norm()) + deviation < proof_clearance;
}

double ClearanceLowerBound(double proof_clearance, const Eigen::Vector3d& p_q, const Eigen::Vector3d& x) {
  return proof_clearance - (x - p_q).norm();
}

}  // namespace hoverguard
