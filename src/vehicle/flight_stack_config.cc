#include "src/vehicle/flight_stack_config.h"

#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {

void FlightStackConfig::Validate(const std::string& path) const {
  vehicle.Validate(path + ".vehicle");
  controller.Validate(path + ".controller");
  inner_loop.Validate(path + ".inner_loop");
  observer.Validate(path + ".observer");
  reference_filter.Validate(path + ".reference_filter");
  for (int i = 0; i < 3; ++i) RequireFinite(path + ".wind[" + std::to_string(i) + "]", wind_I[i]);
  RequirePositive(path + ".dt", dt);
  if (control_decimation < 1) {
    throw std::invalid_argument(path + ".control_decimation = " +
                                std::to_string(control_decimation) + ": must be >= 1");
  }
  RequirePositive(path + ".log_interval", log_interval);
  if (log_interval < dt) {
    throw std::invalid_argument(path + ".log_interval = " + FormatValue(log_interval) +
                                ": must be >= dt = " + FormatValue(dt));
  }
}

FlightStackConfig PaperFlightStack() {
  FlightStackConfig stack;
  stack.vehicle.limits.enabled = false;
  stack.controller.mass = stack.vehicle.mass;
  stack.observer.mass = stack.vehicle.mass;
  stack.inner_loop.inertia_diagonal = stack.vehicle.inertia_diagonal;
  return stack;
}

}  // namespace hoverguard
