#pragma once
// Section V's high-gain angular-velocity loop on subsystem (4):
//   Gamma = [w]x I w_d - I K_w (w - w_d),   K_w = diag(20, 20, 20).
// With (4), I w_dot = -w x I w + Gamma, the gyroscopic term cancels at w = w_d; for a
// constant w_d and K_w = k I_3, I (w - w_d) decays exactly as e^{-k t} (each axis of w - w_d
// does so alone only when the motion is about one principal axis).

#include <string>

#include <Eigen/Core>

namespace hoverguard {

struct InnerRateLoopParams {
  Eigen::Vector3d k_omega = Eigen::Vector3d::Constant(20.0);  // [1/s] each > 0
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d(0.045, 0.045, 0.030);  // [kg m^2] model of I
  void Validate(const std::string& path) const;
};

class InnerRateLoop {
 public:
  explicit InnerRateLoop(const InnerRateLoopParams& params);  // validates, path "inner_loop"
  // Torque Gamma [N m] in the body frame.
  Eigen::Vector3d Compute(const Eigen::Vector3d& omega_B, const Eigen::Vector3d& omega_d_B) const;

 private:
  InnerRateLoopParams params_;
};

}  // namespace hoverguard
