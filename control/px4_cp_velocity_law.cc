#include "control/px4_cp_velocity_law.h"

#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {


Px4CpVelocityLaw::Px4CpVelocityLaw(const LawPlatform& platform, const Px4Params& params)
    : platform_(platform), params_(params), filter_(platform.prefilter) {
  params_.Validate("avoidance.px4_cp_velocity");
}

std::unique_ptr<AvoidanceLawState> Px4CpVelocityLaw::Initial(const LawVehicleState& vehicle) const {
  auto state = std::make_unique<Px4CpVelocityLawState>();
  state->activated = vehicle.t;
  return state;
}

void Px4CpVelocityLaw::Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
                               const LawVehicleState& vehicle) const {
  if (!obstacles.returns.valid) return;
  AddPx4Returns(obstacles.returns, obstacles.time, Px4Yaw(vehicle.q_IB), params_.band_half_height,
                &LawStateAs<Px4CpVelocityLawState>(state, "px4_cp_velocity").map);
}

Px4CpVelocityLaw::Tick Px4CpVelocityLaw::Compute(const Px4CpVelocityLawState& state,
                                                 const Eigen::Vector3d& stick_I,
                                                 const LawVehicleState& vehicle) const {
  Tick tick;
  tick.hold = state.hold;
  tick.last_warning = state.last_warning;
  const double t = vehicle.t;
  Eigen::Vector2d w = stick_I.head<2>();
  if (w.norm() > params_.mpc_vel_manual) w *= params_.mpc_vel_manual / w.norm();
  Eigen::Vector2d limited = Eigen::Vector2d::Zero();
  if (!state.hold) {
    tick.cp = Px4ConstrainVelocitySetpoint(params_, state.map, t, Px4Yaw(vehicle.q_IB), w,
                                           vehicle.xdot_I.head<2>());
    limited = tick.cp.velocity;
    if (!tick.cp.data_present && t - state.last_warning > 1.0 && t - state.activated > 1.0) {
      if (t - state.map.newest > kPx4TimeoutHold && t - state.activated > kPx4TimeoutHold) {
        tick.hold = true;
      }
      tick.last_warning = t;
    }
  }
  LawOutput& out = tick.output;
  out.reference = ReferenceFilter::Output(state.filter);
  out.limited_I << limited, stick_I.z();
  out.correction_I = out.reference.xdot - ReferenceFilter::Output(state.shadow).xdot;
  if (tick.cp.limiting_bin >= 0) {
    out.sigma_max = w.norm() - tick.cp.speed_limit;
    out.sigma_max_plane = tick.cp.limiting_bin;
  }
  const Px4MapView view = ViewPx4Map(state.map, t);
  for (int i = 0; i < kPx4BinCount; ++i) {
    if (view.distance[i] < state.map.max_range[i]) ++out.planes;
  }
  out.intervening = (limited - stick_I.head<2>()).norm() > 0.05;
  return tick;
}

LawOutput Px4CpVelocityLaw::Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                                     const LawVehicleState& vehicle) const {
  return Compute(LawStateAs<Px4CpVelocityLawState>(state, "px4_cp_velocity"), stick_I, vehicle)
      .output;
}

void Px4CpVelocityLaw::Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                            const LawVehicleState& vehicle, const LawOutput&, double dt) const {
  RequirePositive("px4_cp_velocity: Step dt", dt);
  Px4CpVelocityLawState& s = LawStateAs<Px4CpVelocityLawState>(state, "px4_cp_velocity");
  const Tick tick = Compute(s, stick_I, vehicle);
  s.hold = tick.hold;
  s.last_warning = tick.last_warning;
  s.filter = filter_.Step(s.filter, tick.output.limited_I, dt);
  s.shadow = filter_.Step(s.shadow, stick_I, dt);
}

std::unique_ptr<AvoidanceLaw> MakePx4CpVelocityLaw(const LawPlatform& platform,
                                                   const LawParameters& params) {
  Px4Params p;
  p.cp_dist = params.Number("cp_dist", p.cp_dist);
  p.cp_delay = params.Number("cp_delay", p.cp_delay);
  p.cp_guide_ang = params.Number("cp_guide_ang", p.cp_guide_ang);
  p.cp_go_no_data = params.Flag("cp_go_no_data", p.cp_go_no_data);
  p.mpc_xy_p = params.Number("mpc_xy_p", p.mpc_xy_p);
  p.mpc_acc_hor = params.Number("mpc_acc_hor", p.mpc_acc_hor);
  p.mpc_jerk_max = params.Number("mpc_jerk_max", p.mpc_jerk_max);
  p.mpc_vel_manual = params.Number("mpc_vel_manual", p.mpc_vel_manual);
  p.band_half_height = params.Number("band_half_height", p.band_half_height);
  p.Validate(params.path().empty() ? "avoidance.px4_cp_velocity" : params.path());
  params.RequireAllUsed();
  return std::make_unique<Px4CpVelocityLaw>(platform, p);
}

}  // namespace hoverguard
