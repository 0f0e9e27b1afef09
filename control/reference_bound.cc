#include "control/reference_bound.h"

#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {

namespace {

void RequirePositiveOrInfinite(const std::string& path, double value) {
  if (value == std::numeric_limits<double>::infinity()) return;
  RequirePositive(path, value);
}

}  // namespace

void ReferenceBoundParams::Validate(const std::string& path) const {
  RequirePositiveOrInfinite(path + ".max_speed", max_speed);
  RequirePositiveOrInfinite(path + ".max_accel", max_accel);
  if (knee <= 0.0 || knee >= 1.0) {
    throw std::invalid_argument(path + ".knee = " + FormatValue(knee) + ": must be in (0, 1)");
  }
}

SaturatedVector SaturateRadially(double limit, double knee, const Eigen::Vector3d& u,
                                 const Eigen::Vector3d& u_dot, const Eigen::Vector3d& u_ddot) {
  SaturatedVector out;
  const double x = u.norm();
  const double k = knee * limit;
  if (!(x > k) || !std::isfinite(limit)) {  // identity (also for limit = inf)
    out.y = u;
    out.y_dot = u_dot;
    out.y_ddot = u_ddot;
    return out;
  }
  out.active = true;
  // s(x) = k + w tanh((x - k)/w), w = limit - k, and its derivatives.
  const double w = limit - k;
  const double th = std::tanh((x - k) / w);
  const double s = k + w * th;
  const double s1 = 1.0 - th * th;
  const double s2 = -2.0 * th * s1 / w;
  // S(u) = g(x) u with g = s/x; g' = s'/x - s/x^2, g'' = s''/x - 2 s'/x^2 + 2 s/x^3.
  const double g = s / x;
  const double g1 = s1 / x - s / (x * x);
  const double g2 = s2 / x - 2.0 * s1 / (x * x) + 2.0 * s / (x * x * x);
  // x_dot = <u, u_dot>/x, x_ddot = (|u_dot|^2 + <u, u_ddot> - x_dot^2)/x.
  const double x_dot = u.dot(u_dot) / x;
  const double x_ddot = (u_dot.squaredNorm() + u.dot(u_ddot) - x_dot * x_dot) / x;
  const double g_dot = g1 * x_dot;
  const double g_ddot = g2 * x_dot * x_dot + g1 * x_ddot;
  out.y = g * u;
  out.y_dot = g * u_dot + g_dot * u;
  out.y_ddot = g * u_ddot + 2.0 * g_dot * u_dot + g_ddot * u;
  return out;
}

BoundedReference BoundReference(const ReferenceBoundParams& params, const VelocityReference& raw) {
  BoundedReference out;
  const SaturatedVector v = SaturateRadially(params.max_speed, params.knee, raw.xdot, raw.xddot, raw.x3);
  // The acceleration map needs only its first derivative (x_r^(3)); its input's second
  // derivative (x_r^(4)) is not known and not needed.
  const SaturatedVector a =
      SaturateRadially(params.max_accel, params.knee, v.y_dot, v.y_ddot, Eigen::Vector3d::Zero());
  out.reference.xdot = v.y;
  out.reference.xddot = a.y;
  out.reference.x3 = a.y_dot;
  out.speed_bounded = v.active;
  out.accel_bounded = a.active;
  return out;
}

}  // namespace hoverguard
