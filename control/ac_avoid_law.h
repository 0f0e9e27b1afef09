#pragma once
// "ac_avoid": ArduPilot Copter's simple avoidance with a proximity sensor, as an AvoidanceLaw
// (control/avoidance_law.h). The stick is the desired velocity AC_Avoid::adjust_velocity limits
// (as Copter's position-controlled modes pass theirs); the pieces follow the source file by file:
//   the boundary: AP_Proximity/AP_Proximity_Boundary_3D.cpp   (control/ac_avoid_boundary.h)
//   the limits:   AC_Avoidance/AC_Avoid.cpp, slide behaviour   (control/ac_avoid_velocity.h)
//   the math:     AP_Math/control.cpp sqrt_controller          (control/ac_avoid_math.h)
// Needs the lidar's returns (RangeReturns); each Deliver() is one scan pushed into the boundary at
// the vehicle's yaw. ArduPilot's defaults throughout (Params).
//
// Output: AC_Avoid's velocity is piecewise constant between perception updates and its
// AVOID_ACCEL_MAX rate limit bounds its change but not its jerk, so it is passed through the
// joystick prefilter (control/reference_filter.h with platform.prefilter, the stick's own filter
// in the paper's law) whose state gives x_dot_r, x_ddot_r, x_r^(3) bounded and consistent. On
// ArduPilot the position controller's input shaping plays this part; the prefilter keeps the
// comparison with the other laws on the same smoothing.
//
// Choices the source leaves open, made here:
//   horizontal A = min(LOIT_ACC_MAX, AC_AVOID_ACCEL_CMSS_MAX = 1 m/s^2) (Loiter's accel, the mode a
//   pilot flies with a stick and GPS); vertical A_z = PILOT_ACCEL_Z (uncapped, as the source);
//   the whole 3D stick goes through adjust_velocity (Guided-style; Loiter would drop the vertical);
//   dt of sqrt_controller and limit_accel = the control interval; time = LawVehicleState::t.

#include <memory>
#include <string>

#include "control/ac_avoid_boundary.h"
#include "control/ac_avoid_velocity.h"
#include "control/avoidance_law.h"
#include "control/reference_filter.h"

namespace hoverguard {

class AcAvoidLaw : public AvoidanceLaw {
 public:
  struct Params {
    double avoid_margin = 2.0;       // [m] > 0, AVOID_MARGIN, default 2
    int avoid_behave = 0;            // AVOID_BEHAVE, default 0 (slide, Copter); 1 (stop, Rover's
                                     // default) is not implemented and refused
    double avoid_backup_spd = 0.75;  // [m/s] >= 0, AVOID_BACKUP_SPD, default 0.75 (0: off)
    double avoid_backup_dz = 0.1;    // [m] >= 0, AVOID_BACKUP_DZ, default 0.1
    double avoid_backz_spd = 0.75;   // [m/s] >= 0, AVOID_BACKZ_SPD, default 0.75 (0: off)
    double avoid_accel_max = 3.0;    // [m/s^2] >= 0, AVOID_ACCEL_MAX, default 3 (0: off)
    double psc_ne_pos_p = 1.0;       // [1/s] >= 0, PSC_NE_POS_P (PSC_POSXY_P before), default 1
    double psc_d_pos_p = 1.0;        // [1/s] >= 0, PSC_D_POS_P (PSC_POSZ_P before), default 1
    double loit_acc_max = 500.0;     // [cm/s^2] > 0, LOIT_ACC_MAX, default 500
    double pilot_accel_z = 250.0;    // [cm/s^2] > 0, PILOT_ACCEL_Z, default 250
    double prx_filt = 0.25;          // [Hz] >= 0, PRX_FILT, default 0.25 (0: unfiltered)
    void Validate(const std::string& path) const;
  };

  struct State : AvoidanceLawState {
    ac_avoid::ProximityBoundary boundary = ac_avoid::InitialBoundary();
    ac_avoid::AccelLimitState accel;
    ReferenceFilterState filter;        // the prefilter fed with AC_Avoid's output
    ReferenceFilterState stick_filter;  // the prefilter fed with the stick (for correction_I)
    std::unique_ptr<AvoidanceLawState> Clone() const override {
      return std::make_unique<State>(*this);
    }
  };

  AcAvoidLaw(const LawPlatform& platform, const Params& params);  // validates

  std::string name() const override { return "ac_avoid"; }
  LawNeeds needs() const override {
    LawNeeds n;
    n.returns = true;
    return n;
  }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const override;
  void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
               const LawVehicleState& vehicle) const override;
  LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                     const LawVehicleState& vehicle) const override;
  void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
            const LawVehicleState& vehicle, const LawOutput& output, double dt) const override;

  const ac_avoid::AvoidSettings& settings() const { return settings_; }
  // AC_Avoid's velocity (before the prefilter), world NED [m/s], and the limit_accel state after it.
  Eigen::Vector3d Limited(const State& state, const Eigen::Vector3d& stick_I,
                          const LawVehicleState& vehicle, ac_avoid::AdjustResult* result) const;

 private:
  LawPlatform platform_;
  Params params_;
  ac_avoid::AvoidSettings settings_;
  ReferenceFilter filter_;
};

// The vehicle's yaw [rad] from q_IB (the heading of body x in the NED frame).
double YawOf(const Eigen::Quaterniond& q_IB);

// Reads every parameter under its ArduPilot name in lower case (avoid_margin, avoid_behave,
// avoid_backup_spd, avoid_backup_dz, avoid_backz_spd, avoid_accel_max, psc_ne_pos_p, psc_d_pos_p,
// loit_acc_max, pilot_accel_z, prx_filt), validates, refuses unknown keys.
std::unique_ptr<AvoidanceLaw> MakeAcAvoidLaw(const LawPlatform& platform, const LawParameters& params);

}  // namespace hoverguard
