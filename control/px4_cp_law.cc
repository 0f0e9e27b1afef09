#include "control/px4_cp_law.h"

#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {


Px4CpLaw::Px4CpLaw(const LawPlatform& platform, const Px4Params& params)
    : platform_(platform), params_(params), vertical_filter_(platform.prefilter) {
  params_.Validate("avoidance.px4_cp");
  RequirePositive("platform.dt_control", platform_.dt_control);
}

std::unique_ptr<AvoidanceLawState> Px4CpLaw::Initial(const LawVehicleState& vehicle) const {
  auto state = std::make_unique<Px4CpLawState>();
  state->activated = vehicle.t;
  return state;
}

void Px4CpLaw::Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
                       const LawVehicleState& vehicle) const {
  if (!obstacles.returns.valid) return;  // nothing measured: the bins age
  AddPx4Returns(obstacles.returns, obstacles.time, Px4Yaw(vehicle.q_IB), params_.band_half_height,
                &LawStateAs<Px4CpLawState>(state, "px4_cp").map);
}

Px4CpLaw::Tick Px4CpLaw::Compute(const Px4CpLawState& state, const Eigen::Vector3d& stick_I,
                                 const LawVehicleState& vehicle, double dt) const {
  Tick tick{LawOutput{}, Px4CpResult{}, state};
  Px4CpLawState& next = tick.next;
  const double t = vehicle.t;
  const double to_speed = params_.mpc_vel_manual / (2.0 * params_.mpc_acc_hor);

  const Eigen::Vector2d unit_stick = Px4UnitStick(params_, stick_I.head<2>());
  const Eigen::Vector2d a_stick = Px4StickToAcceleration(params_, unit_stick);
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d unit_stick_used = Eigen::Vector2d::Zero();  // Hold: as with the stick released
  if (!state.hold) {
    tick.cp = Px4ModifyAccelerationSetpoint(params_, state.map, t, Px4Yaw(vehicle.q_IB), a_stick,
                                            state.xy.velocity);
    a = tick.cp.acceleration;
    unit_stick_used = unit_stick;
    if (!tick.cp.data_present && t - state.last_warning > 1.0 && t - state.activated > 1.0) {
      if (t - state.map.newest > kPx4TimeoutHold && t - state.activated > kPx4TimeoutHold) {
        next.hold = true;
      }
      next.last_warning = t;
    }
  }
  next.xy = Px4IntegrateStickAcceleration(params_, state.xy, unit_stick_used, a, dt);
  next.shadow = Px4IntegrateStickAcceleration(params_, state.shadow, unit_stick, a_stick, dt);
  next.vertical = vertical_filter_.Step(state.vertical, Eigen::Vector3d(0.0, 0.0, stick_I.z()), dt);

  LawOutput& out = tick.output;
  const VelocityReference vertical = ReferenceFilter::Output(state.vertical);
  out.reference.xdot << next.xy.velocity, vertical.xdot.z();
  out.reference.xddot << next.xy.acceleration, vertical.xddot.z();
  out.reference.x3 << (next.xy.acceleration - state.xy.acceleration) / dt, vertical.x3.z();
  out.limited_I << a * to_speed, stick_I.z();
  out.correction_I << next.xy.velocity - next.shadow.velocity, 0.0;
  if (tick.cp.constraint_bin >= 0 && tick.cp.constraint < 0.0) {
    out.sigma_max = -tick.cp.constraint * to_speed;
    out.sigma_max_plane = tick.cp.constraint_bin;
  }
  const Px4MapView view = ViewPx4Map(state.map, t);
  for (int i = 0; i < kPx4BinCount; ++i) {
    if (view.distance[i] < state.map.max_range[i]) ++out.planes;
  }
  out.intervening = (out.limited_I.head<2>() - unit_stick * params_.mpc_vel_manual).norm() > 0.05;
  return tick;
}

LawOutput Px4CpLaw::Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                             const LawVehicleState& vehicle) const {
  return Compute(LawStateAs<Px4CpLawState>(state, "px4_cp"), stick_I, vehicle,
                 platform_.dt_control)
      .output;
}

void Px4CpLaw::Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                    const LawVehicleState& vehicle, const LawOutput&, double dt) const {
  RequirePositive("px4_cp: Step dt", dt);
  Px4CpLawState& s = LawStateAs<Px4CpLawState>(state, "px4_cp");
  s = Compute(s, stick_I, vehicle, dt).next;
}

std::unique_ptr<AvoidanceLaw> MakePx4CpLaw(const LawPlatform& platform,
                                           const LawParameters& params) {
  Px4Params p;
  p.cp_dist = params.Number("cp_dist", p.cp_dist);
  p.cp_delay = params.Number("cp_delay", p.cp_delay);
  p.cp_guide_ang = params.Number("cp_guide_ang", p.cp_guide_ang);
  p.cp_go_no_data = params.Flag("cp_go_no_data", p.cp_go_no_data);
  p.mpc_xy_p = params.Number("mpc_xy_p", p.mpc_xy_p);
  p.mpc_xy_vel_p_acc = params.Number("mpc_xy_vel_p_acc", p.mpc_xy_vel_p_acc);
  p.mpc_acc_hor = params.Number("mpc_acc_hor", p.mpc_acc_hor);
  p.mpc_jerk_max = params.Number("mpc_jerk_max", p.mpc_jerk_max);
  p.mpc_vel_manual = params.Number("mpc_vel_manual", p.mpc_vel_manual);
  p.mpc_tiltmax_air = params.Number("mpc_tiltmax_air", p.mpc_tiltmax_air);
  p.band_half_height = params.Number("band_half_height", p.band_half_height);
  p.Validate(params.path().empty() ? "avoidance.px4_cp" : params.path());
  params.RequireAllUsed();
  return std::make_unique<Px4CpLaw>(platform, p);
}

}  // namespace hoverguard
