#include "control/reference_filter.h"

#include <cmath>

#include <Eigen/Dense>

#include "control/parameter_checks.h"

namespace hoverguard {

void ReferenceFilterParams::Validate(const std::string& path) const {
  RequirePositive(path + ".bandwidth", bandwidth);
}

ReferenceFilter::ReferenceFilter(const ReferenceFilterParams& params) : params_(params) {
  params_.Validate("reference_filter");
}

ReferenceFilterState ReferenceFilter::Step(const ReferenceFilterState& state,
                                           const Eigen::Vector3d& stick, double dt) const {
  // Per axis, z = (v - u, v_dot, v_ddot) obeys z_dot = A z with the companion matrix of (s + w)^3.
  // N = A + w I is nilpotent (Cayley-Hamilton), so exp(A dt) = e^{-w dt} (I + N dt + N^2 dt^2 / 2).
  const double w = params_.bandwidth;
  Eigen::Matrix3d A;
  A << 0, 1, 0, 0, 0, 1, -w * w * w, -3 * w * w, -3 * w;
  const Eigen::Matrix3d N = A + w * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Phi =
      std::exp(-w * dt) * (Eigen::Matrix3d::Identity() + N * dt + 0.5 * dt * dt * N * N);

  Eigen::Matrix3d Z;  // rows: v - u, a, jerk; columns: axes
  Z.row(0) = (state.v - stick).transpose();
  Z.row(1) = state.a.transpose();
  Z.row(2) = state.jerk.transpose();
  const Eigen::Matrix3d next = Phi * Z;

  ReferenceFilterState out;
  out.v = next.row(0).transpose() + stick;
  out.a = next.row(1).transpose();
  out.jerk = next.row(2).transpose();
  return out;
}

}  // namespace hoverguard
