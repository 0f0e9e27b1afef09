#include "control/external_force_observer.h"

#include "control/parameter_checks.h"

namespace hoverguard {

void ExternalForceObserverParams::Validate(const std::string& path) const {
  RequirePositive(path + ".bandwidth", bandwidth);
  RequirePositive(path + ".mass", mass);
}

ExternalForceObserver::ExternalForceObserver(const ExternalForceObserverParams& params)
    : params_(params) {
  params_.Validate("observer");
}

ExternalForceObserverState ExternalForceObserver::Step(const ExternalForceObserverState& s,
                                                       const Eigen::Vector3d& xdot_I,
                                                       const Eigen::Quaterniond& q_IB,
                                                       double thrust, double dt) const {
  const double w = params_.bandwidth, m = params_.mass;
  const double l1 = 3.0 * w, l2 = 3.0 * w * w, l3 = w * w * w;
  const Eigen::Vector3d error = xdot_I - s.xdot_hat;
  const Eigen::Vector3d thrust_force_I = -thrust * (q_IB * Eigen::Vector3d::UnitZ());
  ExternalForceObserverState next;
  next.xdot_hat = s.xdot_hat + dt * ((thrust_force_I + s.F_hat) / m + l1 * error);
  next.F_hat = s.F_hat + dt * (s.F_dot_hat + m * l2 * error);
  next.F_dot_hat = s.F_dot_hat + dt * (m * l3 * error);
  return next;
}

}  // namespace hoverguard
