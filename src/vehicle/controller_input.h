#pragma once
// What the velocity controller (8) is given at a control tick, shared by the paper's single-wall
// loop and the mission runner: the measured attitude and velocity, the reference of eq. (10), and
// F_e, F_e_dot either from the high-gain observer (Section V) or, with
// stack.use_true_external_force, from the true model.

#include <Eigen/Core>

#include "control/external_force_observer.h"
#include "control/reference_modification.h"
#include "control/velocity_controller.h"
#include "src/vehicle/flight_stack_config.h"
#include "src/vehicle/rigid_body_dynamics.h"

namespace hoverguard {

VelocityControllerInput ControllerInput(const FlightStackConfig& stack, const RigidBodyState& body,
                                        const Eigen::Vector3d& xddot_I,
                                        const ExternalForceObserverState& observer,
                                        const VelocityReference& reference);
// The same with the true F_e taken at `wind_I` instead of stack.wind_I (injected gusts:
// src/vehicle/vehicle_faults.h).
VelocityControllerInput ControllerInput(const FlightStackConfig& stack, const RigidBodyState& body,
                                        const Eigen::Vector3d& xddot_I,
                                        const ExternalForceObserverState& observer,
                                        const VelocityReference& reference,
                                        const Eigen::Vector3d& wind_I);

}  // namespace hoverguard
