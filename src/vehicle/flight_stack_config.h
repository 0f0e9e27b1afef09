#pragma once
// The vehicle and its flight stack (controller (8), inner loop, F_e observer, joystick prefilter),
// shared by the paper's single-wall simulations and the cluttered-world missions.

#include <string>

#include <Eigen/Core>

#include "control/external_force_observer.h"
#include "control/inner_rate_loop.h"
#include "control/reference_filter.h"
#include "control/velocity_controller.h"
#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

// Everything of the vehicle and its flight stack; the same for every paper simulation.
struct FlightStackConfig {
  VehicleParams vehicle;
  VelocityControllerParams controller;
  InnerRateLoopParams inner_loop;
  ExternalForceObserverParams observer;
  ReferenceFilterParams reference_filter;
  bool use_true_external_force = false;  // true: the controller is given F_e, F_e_dot exactly
  Eigen::Vector3d wind_I = Eigen::Vector3d::Zero();  // [m/s] constant wind, finite
  double dt = 1e-3;             // [s] > 0, dynamics step (RK4)
  int control_decimation = 1;   // >= 1: the controller runs every this many dynamics steps
  double log_interval = 0.01;   // [s] >= dt, spacing of the recorded trace
  // Throws std::invalid_argument naming the field ("stack.dt = 0: ..."). Also checks that the
  // controller's, observer's and inner loop's models are valid.
  void Validate(const std::string& path = "stack") const;
};

// The stack of Section V: vehicle of vehicle_params.h with its actuator limits off (the paper
// has none), controller gains of Section V, observer on.
FlightStackConfig PaperFlightStack();

}  // namespace hoverguard
