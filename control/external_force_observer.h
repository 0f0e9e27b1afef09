#pragma once
// High-gain observer of the external force F_e and its derivative from the measured velocity
// x_dot and attitude R (Section V, after [8], [9]). Translational model m x_ddot = -T R e3 + F_e
// with F_e modelled as a ramp (F_e'' = 0):
//   x_dot_hat'  = (-T R e3 + F_hat) / m + l1 (x_dot - x_dot_hat)
//   F_hat'      = F_dot_hat + m l2 (x_dot - x_dot_hat)
//   F_dot_hat'  = m l3 (x_dot - x_dot_hat)
// The error obeys s^3 + l1 s^2 + l2 s + l3 = 0; the gains put the three poles at -bandwidth:
// l1 = 3 w, l2 = 3 w^2, l3 = w^3. A constant F_e (gravity, steady wind) is recovered exactly.

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hoverguard {

struct ExternalForceObserverParams {
  double bandwidth = 20.0;  // [rad/s] > 0, triple pole; bandwidth * dt must stay << 1
  double mass = 2.5;        // [kg] > 0, the observer's model of m
  void Validate(const std::string& path) const;
};

struct ExternalForceObserverState {
  Eigen::Vector3d xdot_hat = Eigen::Vector3d::Zero();   // [m/s]
  Eigen::Vector3d F_hat = Eigen::Vector3d::Zero();      // [N]
  Eigen::Vector3d F_dot_hat = Eigen::Vector3d::Zero();  // [N/s]
};

class ExternalForceObserver {
 public:
  explicit ExternalForceObserver(const ExternalForceObserverParams& params);  // path "observer"
  // One forward-Euler step of length dt, with the thrust T applied over that step.
  ExternalForceObserverState Step(const ExternalForceObserverState& state,
                                  const Eigen::Vector3d& xdot_measured_I,
                                  const Eigen::Quaterniond& q_IB, double thrust, double dt) const;

 private:
  ExternalForceObserverParams params_;
};

}  // namespace hoverguard
