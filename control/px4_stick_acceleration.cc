#include "control/px4_stick_acceleration.h"

#include <algorithm>
#include <cmath>

namespace hoverguard {

namespace {
constexpr double kFltEpsilon = 1.1920929e-7;
constexpr double kOneG = 9.80665;  // CONSTANTS_ONE_G

int Sign(double x) { return (0.0 < x) - (x < 0.0); }
double SqrtLinear(double x) { return x < 0.0 ? 0.0 : (x < 1.0 ? std::sqrt(x) : x); }
Eigen::Vector2d UnitOrZero(const Eigen::Vector2d& v) {
  const double n = v.norm();
  return n > kFltEpsilon ? Eigen::Vector2d(v / n) : Eigen::Vector2d::Zero();
}
}  // namespace

Eigen::Vector2d Px4UnitStick(const Px4Params& params, const Eigen::Vector2d& stick_velocity) {
  Eigen::Vector2d s = stick_velocity / params.mpc_vel_manual;
  const double n = s.norm();
  if (n > 1.0) s /= n;  // Sticks::limitStickUnitLengthXY
  return s;
}

Eigen::Vector2d Px4StickToAcceleration(const Px4Params& params, const Eigen::Vector2d& unit_stick) {
  return unit_stick * (2.0 * params.mpc_acc_hor);
}

Px4StickAccelerationState Px4IntegrateStickAcceleration(const Px4Params& params,
                                                        const Px4StickAccelerationState& state,
                                                        const Eigen::Vector2d& unit_stick,
                                                        const Eigen::Vector2d& acceleration,
                                                        double dt) {
  Px4StickAccelerationState next = state;
  Eigen::Vector2d a = acceleration;

  // 2. Drag (calculateDrag), the brake boost filter first (AlphaFilter, tau 0.8 s).
  const bool released = unit_stick.squaredNorm() < kFltEpsilon;
  const double boost_target = released ? std::max(2.0, std::sqrt(params.mpc_vel_manual)) : 1.0;
  next.brake_boost += dt / (0.8 + dt) * (boost_target - state.brake_boost);
  const double drag_coefficient =
      2.0 * params.mpc_acc_hor / params.mpc_vel_manual * next.brake_boost;
  const Eigen::Vector2d& v = state.velocity;
  const Eigen::Vector2d v_sqrt = UnitOrZero(v) * SqrtLinear(v.norm());
  const double brake_scale =
      std::clamp(next.brake_boost - 1.0, 0.0, 1.0);  // interpolate(1..2 -> 0..1)
  Eigen::Vector2d drag = drag_coefficient * (brake_scale * v_sqrt + (1.0 - brake_scale) * v);
  if ((a.squaredNorm() < kFltEpsilon || Sign(state.acceleration.x()) != Sign(a.x()) ||
       Sign(state.acceleration.y()) != Sign(a.y())) &&
      v.squaredNorm() < drag.squaredNorm() * dt * dt) {
    drag.setZero();
    next.velocity.setZero();
  }
  a -= drag;

  // 3. Jerk limit (applyJerkLimit): slew rates along the direction of the change.
  const Eigen::Vector2d dir = UnitOrZero(a - state.acceleration);
  for (int axis = 0; axis < 2; ++axis) {
    const double max_step = std::abs(dir[axis]) * params.mpc_jerk_max * dt;
    next.slew[axis] += std::clamp(a[axis] - state.slew[axis], -max_step, max_step);
    a[axis] = next.slew[axis];
  }

  // 4. Tilt limit (applyTiltLimit).
  const double a_tilt_max = std::tan(params.mpc_tiltmax_air * M_PI / 180.0) * kOneG;
  const double a_norm = a.norm();
  if (a_norm > a_tilt_max) a *= a_tilt_max / a_norm;

  // 5. Integrate.
  next.velocity += a * dt;
  next.acceleration = a;
  return next;
}

}  // namespace hoverguard
