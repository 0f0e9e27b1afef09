#pragma once
// PX4's StickAccelerationXY (PX4-Autopilot main:
// src/modules/flight_mode_manager/tasks/Utility/StickAccelerationXY.cpp; Position mode with
// MPC_POS_MODE 4), horizontal, per control tick:
//   1. stick -> acceleration: a = stick * 2 MPC_ACC_HOR (the stick of unit length at most;
//      "because of drag the average acceleration is half");  [Px4StickToAcceleration]
//   (Collision Prevention modifies a here, from the velocity setpoint v:
//   control/px4_collision_prevention.h)
//   2. drag: a -= (2 MPC_ACC_HOR / MPC_VEL_MANUAL) * boost * v_mix, where the brake boost is a
//      first-order filter (time constant 0.8 s) toward max(2, sqrt(MPC_VEL_MANUAL)) with the stick
//      released and toward 1 otherwise, and v_mix blends v with unit(v) sqrt_linear(|v|) by
//      brake_scale = clamp(boost - 1, 0, 1); if a is ~0 or changes sign on an axis and v is
//      smaller than one tick of drag, v and the drag are zeroed (no oscillation around 0);
//   3. jerk limit: per axis a slew rate of MPC_JERK_MAX |unit(a - a_prev)_axis|;
//   4. tilt limit: |a| <= tan(MPC_TILTMAX_AIR) g;
//   5. v += a dt.
// The reference controller (8) tracks is then x_dot_r = v, x_ddot_r = a, x_r^(3) = (a - a_prev)/dt
// (bounded by MPC_JERK_MAX except where the tilt limit cuts a).
// Not modelled: the stick's expo and deadzone (our stick is already the pilot's velocity intent),
// MPC_VEL_MAN_SIDE/BACK (off by default), the heading-frame rotation (our stick is in world axes),
// and lockPosition (PX4 holds position when v = 0; our output is a velocity reference).

#include <Eigen/Core>

#include "control/px4_params.h"

namespace hoverguard {

struct Px4StickAccelerationState {
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();      // [m/s] _velocity_setpoint
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();  // [m/s^2] _acceleration_setpoint_prev
  Eigen::Vector2d slew = Eigen::Vector2d::Zero();          // [m/s^2] the slew-rate filters' values
  double brake_boost = 1.0;                                // _brake_boost_filter's state
};

// The stick [m/s, world, horizontal] as PX4's unit stick: divided by MPC_VEL_MANUAL, length <= 1.
Eigen::Vector2d Px4UnitStick(const Px4Params& params, const Eigen::Vector2d& stick_velocity);
// Step 1.
Eigen::Vector2d Px4StickToAcceleration(const Px4Params& params, const Eigen::Vector2d& unit_stick);
// Steps 2-5 from `acceleration` (step 1's, after Collision Prevention); the stick decides the
// brake boost. Returns the state after the tick (velocity: v + a dt; acceleration: a).
Px4StickAccelerationState Px4IntegrateStickAcceleration(const Px4Params& params,
                                                        const Px4StickAccelerationState& state,
                                                        const Eigen::Vector2d& unit_stick,
                                                        const Eigen::Vector2d& acceleration,
                                                        double dt);

}  // namespace hoverguard
