#pragma once
// The avoidance law "px4_cp_velocity": PX4's legacy velocity-based Collision Prevention (PX4 up to
// v1.15, velocity-based Position mode; control/px4_collision_prevention_velocity.h) on the
// AvoidanceLaw seam (control/avoidance_law.h). Per control tick: the stick's horizontal velocity
// (length at most MPC_VEL_MANUAL) is limited along its guided direction from the measured velocity
// and the 72-bin map of the lidar's returns (control/px4_obstacle_map.h); the vertical part is
// kept. The result passes through the joystick prefilter (control/reference_filter.h,
// platform.prefilter), whose state gives x_dot_r, x_ddot_r, x_r^(3) (PX4 fed it to the position
// controller directly or through its jerk-limited velocity smoothing; the prefilter stands for
// that smoothing, the same for every law that outputs a velocity setpoint).
// No data for 5 s: Hold, latched (as in control/px4_cp_law.h): the setpoint is 0.
// Diagnostics: limited_I is the constrained setpoint; correction_I the reference minus the
// prefiltered stick; sigma_max the speed taken off the stick (|stick| - limit) with the limiting
// bin as sigma_max_plane; planes the bins holding an obstacle; intervening when the setpoint
// differs from the stick by more than 0.05 m/s.
//
// Parameters (avoidance.px4_cp_velocity.<key>): cp_dist, cp_delay, cp_guide_ang, cp_go_no_data,
// mpc_xy_p, mpc_acc_hor, mpc_jerk_max, mpc_vel_manual, band_half_height (control/px4_params.h).

#include <memory>
#include <string>

#include "control/avoidance_law.h"
#include "control/px4_collision_prevention_velocity.h"
#include "control/px4_obstacle_map.h"
#include "control/px4_params.h"
#include "control/reference_filter.h"

namespace hoverguard {

struct Px4CpVelocityLawState : AvoidanceLawState {
  Px4ObstacleMap map;
  ReferenceFilterState filter;   // the constrained setpoint, prefiltered
  ReferenceFilterState shadow;   // the stick, prefiltered
  double activated = 0.0;        // [s]
  double last_warning = -1e300;  // [s]
  bool hold = false;
  std::unique_ptr<AvoidanceLawState> Clone() const override {
    return std::make_unique<Px4CpVelocityLawState>(*this);
  }
};

class Px4CpVelocityLaw : public AvoidanceLaw {
 public:
  Px4CpVelocityLaw(const LawPlatform& platform, const Px4Params& params);  // validates
  std::string name() const override { return "px4_cp_velocity"; }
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
    Px4CpVelocityResult cp;
    bool hold = false;
    double last_warning = 0.0;
  };
  Tick Compute(const Px4CpVelocityLawState& state, const Eigen::Vector3d& stick_I,
               const LawVehicleState& vehicle) const;

  LawPlatform platform_;
  Px4Params params_;
  ReferenceFilter filter_;
};

std::unique_ptr<AvoidanceLaw> MakePx4CpVelocityLaw(const LawPlatform& platform,
                                                   const LawParameters& params);

}  // namespace hoverguard
