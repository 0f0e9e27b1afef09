#pragma once
// ArduPilot's scalar helpers that simple avoidance (control/ac_avoid_law.h) is built on, in the
// source's units (cm, cm/s, cm/s^2: the epsilon tests below are unit-dependent, so the law
// computes in centimetres as AC_Avoid does).
//   AP_Math/AP_Math.h:  is_zero, is_positive, is_negative compare against FLT_EPSILON;
//   AP_Math/control.cpp: sqrt_controller(error, p, second_ord_lim, dt);
//   AC_Avoidance/AC_Avoid.cpp: get_max_speed(kP, accel, distance, dt).

#include <cmath>

namespace hoverguard::ac_avoid {

constexpr double kFltEpsilon = 1.1920928955078125e-07;  // FLT_EPSILON

inline bool IsZero(double x) { return std::fabs(x) < kFltEpsilon; }
inline bool IsPositive(double x) { return x >= kFltEpsilon; }
inline bool IsNegative(double x) { return x <= -kFltEpsilon; }
inline double SafeSqrt(double x) { return x > 0.0 ? std::sqrt(x) : 0.0; }  // 0 for x <= 0, NaN

// control.cpp sqrt_controller: linear p*e within L = A/p^2 of zero, sign(e) sqrt(2A(|e| - L/2))
// beyond (the speed from which deceleration A stops exactly at the target), clamped to |e|/dt
// so the last step does not overshoot. A <= 0: p*e; p == 0: sign(e) sqrt(2A|e|).
double SqrtController(double error, double p, double second_ord_lim, double dt);

// AC_Avoid::get_max_speed: the speed that can still stop within `distance`:
// kP == 0 ? sqrt(2 A d) : sqrt_controller(d, kP, A, dt).
double MaxSpeed(double kP, double accel, double distance, double dt);

}  // namespace hoverguard::ac_avoid
