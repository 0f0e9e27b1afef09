#include "control/ac_avoid_math.h"

#include <algorithm>

namespace hoverguard::ac_avoid {

double SqrtController(double error, double p, double second_ord_lim, double dt) {
  double rate;
  if (IsNegative(second_ord_lim) || IsZero(second_ord_lim)) {
    rate = error * p;
  } else if (IsZero(p)) {
    if (IsPositive(error)) {
      rate = SafeSqrt(2.0 * second_ord_lim * error);
    } else if (IsNegative(error)) {
      rate = -SafeSqrt(2.0 * second_ord_lim * -error);
    } else {
      rate = 0.0;
    }
  } else {
    const double linear_dist = second_ord_lim / (p * p);
    if (error > linear_dist) {
      rate = SafeSqrt(2.0 * second_ord_lim * (error - 0.5 * linear_dist));
    } else if (error < -linear_dist) {
      rate = -SafeSqrt(2.0 * second_ord_lim * (-error - 0.5 * linear_dist));
    } else {
      rate = error * p;
    }
  }
  if (IsPositive(dt)) {
    const double bound = std::fabs(error) / dt;
    return std::clamp(rate, -bound, bound);
  }
  return rate;
}

double MaxSpeed(double kP, double accel, double distance, double dt) {
  if (IsZero(kP)) return SafeSqrt(2.0 * distance * accel);
  return SqrtController(distance, kP, accel, dt);
}

}  // namespace hoverguard::ac_avoid
