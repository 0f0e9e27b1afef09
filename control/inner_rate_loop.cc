#include "control/inner_rate_loop.h"

#include <Eigen/Geometry>

#include "control/parameter_checks.h"

namespace hoverguard {

void InnerRateLoopParams::Validate(const std::string& path) const {
  static const char* kAxis[3] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) {
    RequirePositive(path + ".k_omega" + kAxis[i], k_omega[i]);
    RequirePositive(path + ".inertia_diagonal" + kAxis[i], inertia_diagonal[i]);
  }
}

InnerRateLoop::InnerRateLoop(const InnerRateLoopParams& params) : params_(params) {
  params_.Validate("inner_loop");
}

Eigen::Vector3d InnerRateLoop::Compute(const Eigen::Vector3d& omega_B,
                                       const Eigen::Vector3d& omega_d_B) const {
  const Eigen::Vector3d& I = params_.inertia_diagonal;
  return omega_B.cross(I.cwiseProduct(omega_d_B)) -
         I.cwiseProduct(params_.k_omega.cwiseProduct(omega_B - omega_d_B));
}

}  // namespace hoverguard
