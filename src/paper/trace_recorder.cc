#include "src/paper/trace_recorder.h"

#include "control/reference_modification.h"

namespace hoverguard {

void TraceRecorder::OnControl(const ControlTick& tick) {
  if (result_->first_detection_time >= 0) return;
  const WallLawState& state = static_cast<const WallLawState&>(tick.law_state);
  if (!state.has_wall) return;
  const SigmaMeasurement m = law_.Measure(state, tick.vehicle);
  if (m.detected) {
    result_->first_detection_time = tick.t;
    result_->first_detection_d = m.d;
  }
}

void TraceRecorder::OnLog(const ControlTick& tick) {
  const WallLawState& state = static_cast<const WallLawState&>(tick.law_state);
  const SigmaMeasurement m = law_.Measure(state, tick.vehicle);
  const SigmaOutput sigma = law_.Sigma(state, tick.vehicle);
  TraceSample sample;
  sample.t = tick.t;
  sample.d = m.d;
  sample.sigma = sigma.sigma;
  sample.sigma_dot = sigma.sigma_dot;
  sample.sigma_ddot = sigma.sigma_ddot;
  sample.eta = Eta(tick.stick_I, state.wall.n_I);
  sample.detected = m.detected;
  sample.stick_I = tick.stick_I;
  sample.xdot_xi_I = state.prefilter.v;
  sample.xdot_r_I = tick.law_output.reference.xdot;
  sample.p_I = tick.body.p_I;
  sample.xdot_I = tick.vehicle.xdot_I;
  sample.euler_rpy = RollPitchYaw(tick.body.q_IB.toRotationMatrix());
  sample.w_B = tick.body.w_B;
  sample.F_hat_I = tick.controller_input.F_e_I;
  sample.thrust = tick.applied.thrust;
  sample.gamma_norm = tick.command.gamma_I.norm();
  result_->trace.push_back(sample);
}

}  // namespace hoverguard
