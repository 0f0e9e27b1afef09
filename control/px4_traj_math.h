#pragma once
// PX4's math::trajectory::computeMaxSpeedFromDistance (PX4-Autopilot:
// src/lib/mathlib/math/TrajMath.hpp): the largest speed from which a jerk-limited stop fits in
// `distance`, assuming the braking acceleration `accel` is reached after a delay of 2 accel / jerk:
//   v_final^2 = v^2 - 2 accel (distance - 2 v accel / jerk)  solved for v,
//   v = (-b + sqrt(b^2 + 8 accel distance + 4 v_final^2)) / 2,   b = 4 accel^2 / jerk.

#include <cmath>

namespace hoverguard {

inline double Px4MaxSpeedFromDistance(double jerk, double accel, double distance,
                                      double final_speed = 0.0) {
  const double b = 4.0 * accel * accel / jerk;
  const double c = -2.0 * accel * distance - final_speed * final_speed;
  return 0.5 * (-b + std::sqrt(b * b - 4.0 * c));
}

}  // namespace hoverguard
