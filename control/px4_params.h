#pragma once
// The PX4 parameters the two PX4 Collision Prevention laws (control/px4_cp_law.h,
// control/px4_cp_velocity_law.h) read, with PX4's defaults (collisionprevention_params.c and the
// multicopter position-control parameters of PX4-Autopilot main). Mission keys are the PX4 names
// in lower case (avoidance.px4_cp.cp_dist, ...). One exception: CP_DIST is -1 (off) upstream;
// a law that is off is no law, so it defaults to 2 m here, ArduPilot's AVOID_MARGIN default, so
// that both stacks keep the same distance unless a mission says otherwise.

#include <string>

namespace hoverguard {

struct Px4Params {
  double cp_dist = 2.0;           // [m] CP_DIST: distance to keep (PX4 default -1 = off)
  double cp_delay = 0.4;          // [s] CP_DELAY: sensor and estimation delay, default 0.4
  double cp_guide_ang = 30.0;     // [deg] CP_GUIDE_ANG: largest turn toward free space, default 30
  bool cp_go_no_data = false;     // CP_GO_NO_DATA: move toward bins never seen, default 0
  double mpc_xy_p = 0.95;         // [1/s] MPC_XY_P: position gain, default 0.95
  double mpc_xy_vel_p_acc = 1.8;  // [1/s] MPC_XY_VEL_P_ACC: velocity gain, default 1.8
  double mpc_acc_hor = 3.0;       // [m/s^2] MPC_ACC_HOR: horizontal acceleration, default 3
  double mpc_jerk_max = 8.0;      // [m/s^3] MPC_JERK_MAX: jerk limit, default 8
  double mpc_vel_manual = 10.0;   // [m/s] MPC_VEL_MANUAL: full-stick speed, default 10
  double mpc_tiltmax_air = 45.0;  // [deg] MPC_TILTMAX_AIR: tilt limit in flight, default 45
  // Ours (PX4 has no 3D lidar input): the returns whose height differs from the sensor's by at
  // most this enter the bins, so the ground and ceilings a constant-altitude vehicle cannot hit do
  // not; it must be below the flight altitude above ground.
  double band_half_height = 1.0;  // [m]
  void Validate(const std::string& path) const;
};

}  // namespace hoverguard
