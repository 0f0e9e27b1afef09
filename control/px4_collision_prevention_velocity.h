#pragma once
// PX4's legacy velocity-based Collision Prevention (PX4-Autopilot up to v1.15,
// CollisionPrevention::_calculateConstrainedSetpoint(setpoint, curr_pos, curr_vel), used by the
// velocity-based Position mode): it limits the stick's velocity setpoint w (world, horizontal)
// along its own direction, from the measured velocity v:
//   - no fresh data (newest scan older than 0.5 s): w = 0;
//   - |w| <= 0.001 m/s: w unchanged;
//   - else the direction is guided as in main (control/px4_obstacle_map.h), and for every bin with
//     data beyond the min range with n_b . dir > 0:  vp = max(0, v.n_b),
//     s = max(0, d - keep - vp (CP_DELAY + age)) (age only below max range),
//     v_bin = min(MPC_XY_P s, Vmax(s)) / (n_b . dir) (when n_b . dir > 0.01);
//     the speed is min(|w|, min over bins); the stick's bin empty and CP_GO_NO_DATA = 0 (or the bin
//     was seen) gives 0; no bin with data gives 0;
//   - w = dir * speed. No sliding: the whole setpoint is slowed, never turned along a wall.

#include <Eigen/Core>

#include "control/px4_obstacle_map.h"
#include "control/px4_params.h"

namespace hoverguard {

struct Px4CpVelocityResult {
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // [m/s] the constrained setpoint
  bool data_present = false;                           // fresh scan
  int stick_bin = -1, guided_bin = -1;
  double speed_limit = 0.0;  // [m/s] min over bins (|w| when no bin limits)
  int limiting_bin = -1;     // the bin giving it, -1 when none
};

Px4CpVelocityResult Px4ConstrainVelocitySetpoint(const Px4Params& params, const Px4ObstacleMap& map,
                                                 double t, double yaw,
                                                 const Eigen::Vector2d& velocity_sp,
                                                 const Eigen::Vector2d& velocity);

}  // namespace hoverguard
