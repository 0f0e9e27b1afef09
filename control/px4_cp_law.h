#pragma once
// The avoidance law "px4_cp": PX4 Collision Prevention as in PX4-Autopilot main, inside PX4's
// acceleration-based Position mode (MPC_POS_MODE 4), on the AvoidanceLaw seam
// (control/avoidance_law.h). Per control tick, horizontally:
//   stick -> a = unit stick * 2 MPC_ACC_HOR (control/px4_stick_acceleration.h, step 1)
//   -> Collision Prevention on the 72-bin map from the lidar's returns
//      (control/px4_collision_prevention.h, control/px4_obstacle_map.h), with the velocity setpoint
//   -> drag, jerk limit, tilt limit, v += a dt (StickAccelerationXY, steps 2-5).
// Its own integration gives the reference: x_dot_r = v, x_ddot_r = a, x_r^(3) = (a - a_prev)/dt
// (no joystick prefilter horizontally). Vertically PX4 CP does nothing: the stick's vertical part
// goes through the joystick prefilter (control/reference_filter.h, platform.prefilter) unchanged.
// No data for 5 s (TIMEOUT_HOLD_US, checked at most once a second as PX4 does): PX4 switches to
// Hold (Loiter); here the law latches "hold": the stick is ignored and StickAccelerationXY
// brakes to rest as with the stick released (the pilot never switches back in a run).
// Diagnostics: limited_I is the constrained acceleration as the speed it would settle at under
// drag (a MPC_VEL_MANUAL / (2 MPC_ACC_HOR)); correction_I the reference minus the same
// integration without Collision Prevention; sigma_max |c| in the same units with its bin as
// sigma_max_plane; planes the bins holding an obstacle (below max range); intervening when
// limited_I differs from the stick by more than 0.05 m/s.
//
// Parameters (avoidance.px4_cp.<key>): cp_dist, cp_delay, cp_guide_ang, cp_go_no_data, mpc_xy_p,
// mpc_xy_vel_p_acc, mpc_acc_hor, mpc_jerk_max, mpc_vel_manual, mpc_tiltmax_air, band_half_height
// (control/px4_params.h: PX4's defaults, CP_DIST 2 m).

#include <memory>
#include <string>

#include "control/avoidance_law.h"
#include "control/px4_collision_prevention.h"
#include "control/px4_obstacle_map.h"
#include "control/px4_params.h"
#include "control/px4_stick_acceleration.h"
#include "control/reference_filter.h"

namespace hoverguard {

struct Px4CpLawState : AvoidanceLawState {
  Px4ObstacleMap map;
  Px4StickAccelerationState xy;      // with Collision Prevention
  Px4StickAccelerationState shadow;  // the stick's own path (no Collision Prevention)
  ReferenceFilterState vertical;     // the stick's vertical part, prefiltered
  double activated = 0.0;            // [s] _time_activated
  double last_warning = -1e300;      // [s] _last_timeout_warning
  bool hold = false;                 // PX4 switched to Hold
  std::unique_ptr<AvoidanceLawState> Clone() const override {
    return std::make_unique<Px4CpLawState>(*this);
  }
};

class Px4CpLaw : public AvoidanceLaw {
 public:
  Px4CpLaw(const LawPlatform& platform, const Px4Params& params);  // validates
  std::string name() const override { return "px4_cp"; }
  LawNeeds needs() const override { return {false, true}; }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const override;
  void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
               const LawVehicleState& vehicle) const override;
  LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                     const LawVehicleState& vehicle) const override;
  void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
            const LawVehicleState& vehicle, const LawOutput& output, double dt) const override;
  const Px4Params& params() const { return params_; }

 private:
  struct Tick {
    LawOutput output;
    Px4CpResult cp;
    Px4CpLawState next;
  };
  Tick Compute(const Px4CpLawState& state, const Eigen::Vector3d& stick_I,
               const LawVehicleState& vehicle, double dt) const;

  LawPlatform platform_;
  Px4Params params_;
  ReferenceFilter vertical_filter_;
};

// Reads every key above through `params` (defaults: Px4Params), validates, refuses unknown keys.
std::unique_ptr<AvoidanceLaw> MakePx4CpLaw(const LawPlatform& platform,
                                           const LawParameters& params);

}  // namespace hoverguard
