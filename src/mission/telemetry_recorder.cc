#include "src/mission/telemetry_recorder.h"

#include <stdexcept>

namespace hoverguard {

std::size_t TelemetryColumn(const std::string& name) {
  for (std::size_t i = 0; i < kTelemetryColumnCount; ++i) {
    if (name == kTelemetryColumns[i]) return i;
  }
  throw std::invalid_argument("telemetry.csv has no column \"" + name + "\"");
}

void TelemetryRecorder::OnLog(const ControlTick& tick) {
  TelemetrySample sample;
  sample.clearance = tick.measured.clearance;
  sample.nearest_id = tick.measured.nearest_id;
  sample.ground_clearance = tick.measured.ground;
  sample.obstacle_clearance = tick.measured.obstacle;
  sample.obstacle_id = tick.measured.obstacle_id;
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
