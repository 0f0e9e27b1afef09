#pragma once
// Joystick prefilter. A stick step violates H.3 (x_ddot_xi, x_xi^(3) bounded), so x_dot_xi is
// passed through a critically damped third-order low-pass filter, per axis,
//   v^(3) = w^3 (u - v) - 3 w^2 v_dot - 3 w v_ddot,     transfer function w^3 / (s + w)^3,
// whose state (v, v_dot, v_ddot) is (x_dot_xi, x_ddot_xi, x_xi^(3)): all bounded for a bounded
// stick. For a step of size U the acceleration peaks at 2 e^-2 w U = 0.271 w U (at t = 2/w) and
// 95% of the step is reached after 6.30/w; a sinusoid of frequency f is scaled by
// (1 + (2 pi f / w)^2)^-3/2.

#include <string>

#include <Eigen/Core>

#include "control/reference_modification.h"

namespace hoverguard {

struct ReferenceFilterParams {
  double bandwidth = 10.0;  // [rad/s] > 0: the triple pole w
  void Validate(const std::string& path) const;
};

struct ReferenceFilterState {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // x_dot_xi  [m/s]
  Eigen::Vector3d a = Eigen::Vector3d::Zero();      // x_ddot_xi [m/s^2]
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();   // x_xi^(3)  [m/s^3]
};

class ReferenceFilter {
 public:
  explicit ReferenceFilter(const ReferenceFilterParams& params);  // validates, path "reference_filter"

  static VelocityReference Output(const ReferenceFilterState& state) {
    return {state.v, state.a, state.jerk};
  }
  // Advances by dt with the stick held at `stick` (exact zero-order-hold discretisation).
  ReferenceFilterState Step(const ReferenceFilterState& state, const Eigen::Vector3d& stick,
                            double dt) const;

 private:
  ReferenceFilterParams params_;
};

}  // namespace hoverguard
