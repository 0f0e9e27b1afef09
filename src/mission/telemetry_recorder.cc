#include "src/mission/telemetry_recorder.h"

namespace hoverguard {

void TelemetryRecorder::OnLog(const ControlTick& tick) {
  TelemetrySample sample;
  sample.clearance = tick.clearance;
  sample.t = tick.t;
  sample.p_I = tick.body.p_I;
  sample.v_I = tick.vehicle.xdot_I;
  sample.rpy = RollPitchYaw(tick.body.q_IB.toRotationMatrix());
  sample.thrust = tick.applied.thrust;
  sample.stick_I = tick.stick_I;
  sample.limited_I = tick.law_output.limited_I;
  sample.xdot_r_I = tick.law_output.reference.xdot;
  sample.planes = tick.law_output.planes;
  sample.sigma_sum = tick.law_output.correction_I.norm();
  sample.sigma_max = tick.law_output.sigma_max;
  rows_->push_back(sample);
}

}  // namespace hoverguard
