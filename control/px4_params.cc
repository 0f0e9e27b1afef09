#include "control/px4_params.h"

#include "control/parameter_checks.h"

namespace hoverguard {

void Px4Params::Validate(const std::string& path) const {
  RequirePositive(path + ".cp_dist", cp_dist);  // <= 0 switches PX4's CP off: not a law
  RequireNonNegative(path + ".cp_delay", cp_delay);
  RequireInRange(path + ".cp_guide_ang", cp_guide_ang, 0.0, 180.0);
  RequirePositive(path + ".mpc_xy_p", mpc_xy_p);
  RequirePositive(path + ".mpc_xy_vel_p_acc", mpc_xy_vel_p_acc);
  RequirePositive(path + ".mpc_acc_hor", mpc_acc_hor);
  RequirePositive(path + ".mpc_jerk_max", mpc_jerk_max);
  RequirePositive(path + ".mpc_vel_manual", mpc_vel_manual);
  RequireInRange(path + ".mpc_tiltmax_air", mpc_tiltmax_air, 1.0, 89.0);
  RequirePositive(path + ".band_half_height", band_half_height);
}

}  // namespace hoverguard
