#include "src/vehicle/controller_input.h"

#include "src/vehicle/external_force.h"

namespace hoverguard {

VelocityControllerInput ControllerInput(const FlightStackConfig& stack, const RigidBodyState& body,
                                        const Eigen::Vector3d& xddot_I,
                                        const ExternalForceObserverState& observer,
                                        const VelocityReference& reference) {
  return ControllerInput(stack, body, xddot_I, observer, reference, stack.wind_I);
}

VelocityControllerInput ControllerInput(const FlightStackConfig& stack, const RigidBodyState& body,
                                        const Eigen::Vector3d& xddot_I,
                                        const ExternalForceObserverState& observer,
                                        const VelocityReference& reference,
                                        const Eigen::Vector3d& wind_I) {
  VelocityControllerInput in;
  in.q_IB = body.q_IB;
  in.xdot_I = body.VelocityInertial();
  in.reference = reference;
  if (stack.use_true_external_force) {
    in.F_e_I = ExternalForce(stack.vehicle, body.q_IB, in.xdot_I, wind_I);
    in.F_e_dot_I = ExternalForceRate(stack.vehicle, body.q_IB, body.w_B, in.xdot_I, xddot_I,
                                     wind_I);
  } else {
    in.F_e_I = observer.F_hat;
    in.F_e_dot_I = observer.F_dot_hat;
  }
  return in;
}

}  // namespace hoverguard
