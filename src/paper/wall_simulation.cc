#include "src/paper/wall_simulation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "control/reference_modification.h"
#include "src/vehicle/actuator_limits.h"
#include "src/vehicle/controller_input.h"
#include "src/vehicle/rigid_body_dynamics.h"

namespace hoverguard {

void WallScenario::Validate(const std::string& path) const {
  RequirePositive(path + ".duration", duration);
  RequirePositive(path + ".detection_range", detection_range);
  for (int i = 0; i < 3; ++i) RequireFinite(path + ".p0[" + std::to_string(i) + "]", p0_I[i]);
  if (!(std::abs(wall.n_I.norm() - 1.0) < 1e-9)) {
    throw std::invalid_argument(path + ".wall.normal has norm " + FormatValue(wall.n_I.norm()) +
                                ": must be a unit vector");
  }
  RequireFinite(path + ".wall.offset", wall.c);
  const double d0 = wall.Distance(p0_I);
  if (!(d0 > 0.0)) {
    throw std::invalid_argument(path + ".p0: initial distance to the wall d(0) = " +
                                FormatValue(d0) + ": must be > 0 (H.2)");
  }
  sigma.Validate(path + ".sigma");
  chi.Validate(path + ".chi");
}

WallSimulationResult RunWallSimulation(const WallScenario& scenario,
                                       const FlightStackConfig& stack, const StickProfile& stick) {
  scenario.Validate();
  stack.Validate();
  const RigidBodyDynamics dynamics(stack.vehicle);
  const VelocityController controller(stack.controller);
  const InnerRateLoop inner_loop(stack.inner_loop);
  const ExternalForceObserver observer(stack.observer);
  const ReferenceFilter reference_filter(stack.reference_filter);
  const SigmaFilter sigma_filter(scenario.sigma, std::make_shared<PiecewiseChi>(scenario.chi));
  const Plane& wall = scenario.wall;
  const Eigen::Vector3d& wind = stack.wind_I;

  const double dt = stack.dt;
  const double dt_control = dt * stack.control_decimation;
  const long steps = std::lround(scenario.duration / dt);
  // Samples are taken on control ticks: the log interval is rounded to whole control intervals.
  const long log_every =
      std::max(1L, std::lround(stack.log_interval / dt_control)) * stack.control_decimation;

  RigidBodyState body;
  body.p_I = scenario.p0_I;
  ReferenceFilterState reference_state;  // starts at the vehicle's initial velocity (rest)
  SigmaState sigma_state;
  VelocityControllerState controller_state;
  ExternalForceObserverState observer_state;
  observer_state.xdot_hat = body.VelocityInertial();
  observer_state.F_hat = stack.observer.mass * stack.vehicle.gravity * Eigen::Vector3d::UnitZ();

  ActuatorInput input{stack.vehicle.mass * stack.vehicle.gravity, Eigen::Vector3d::Zero()};
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();
  WallSimulationResult result;
  result.trace.reserve(steps / log_every + 2);
  result.min_d = wall.Distance(body.p_I);
  TraceSample sample;

  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d xdot = body.VelocityInertial();
    const Eigen::Vector3d xddot = dynamics.AccelerationInertial(body, input, wind);
    const double d = wall.Distance(body.p_I);
    if (d < result.min_d) {
      result.min_d = d;
      result.min_d_time = t;
    }
    if (!std::isfinite(d) || !xdot.allFinite() || !body.q_IB.coeffs().allFinite()) {
      result.finite = false;
      break;
    }

    if (k % stack.control_decimation == 0) {
      const Eigen::Vector3d stick_now = stick(t);
      // Telemetric (and optical-flow) measurement of the wall.
      SigmaMeasurement m;
      m.detected = d < scenario.detection_range;
      m.d = d;
      m.has_d_dot = scenario.measure_d_dot;
      m.d_dot = wall.DistanceRate(xdot);
      m.has_d_ddot = scenario.measure_d_ddot;
      m.d_ddot = xddot.dot(wall.n_I);
      m.phi_perp = -m.d_dot / d;
      if (m.detected && result.first_detection_time < 0) {
        result.first_detection_time = t;
        result.first_detection_d = d;
      }
      const SigmaOutput sigma = sigma_filter.Evaluate(sigma_state, m);
      const VelocityReference reference = ModifyReference(
          ReferenceFilter::Output(reference_state), {AvoidanceTerm{wall.n_I, sigma}});  // (10)

      const VelocityControllerInput in =
          ControllerInput(stack, body, xddot, observer_state, reference);
      const VelocityControllerOutput command = controller.Compute(controller_state, in);
      const SaturatedCommand applied =
          ApplyActuatorLimits(stack.vehicle.limits, command.thrust, command.omega_d_B);
      result.gamma_guard_steps += command.gamma_guard_active;
      result.attitude_guard_steps += command.attitude_guard_active;
      result.thrust_saturated_steps += applied.thrust_saturated;
      result.rate_saturated_steps += applied.rate_saturated;

      if (k % log_every == 0) {
        sample.t = t;
        sample.d = d;
        sample.sigma = sigma.sigma;
        sample.sigma_dot = sigma.sigma_dot;
        sample.sigma_ddot = sigma.sigma_ddot;
        sample.eta = Eta(stick_now, wall.n_I);
        sample.detected = m.detected;
        sample.stick_I = stick_now;
        sample.xdot_xi_I = reference_state.v;
        sample.xdot_r_I = reference.xdot;
        sample.p_I = body.p_I;
        sample.xdot_I = xdot;
        sample.euler_rpy = RollPitchYaw(body.q_IB.toRotationMatrix());
        sample.w_B = body.w_B;
        sample.F_hat_I = in.F_e_I;
        sample.thrust = applied.thrust;
        sample.gamma_norm = command.gamma_I.norm();
        result.trace.push_back(sample);
      }
      if (k == steps) break;

      // Advance the controller-side states over the control interval.
      observer_state = observer.Step(observer_state, xdot, body.q_IB, applied.thrust, dt_control);
      sigma_state = sigma_filter.Step(sigma_state, m, dt_control);
      controller_state = VelocityController::Step(controller_state, command, dt_control);
      reference_state = reference_filter.Step(reference_state, stick_now, dt_control);
      input.thrust = applied.thrust;
      omega_d = applied.omega_d_B;
    }
    if (k == steps) break;
    input.torque_B = inner_loop.Compute(body.w_B, omega_d);  // inner loop at the dynamics rate
    body = dynamics.Step(body, input, wind, dt);
    ++result.steps;
  }
  return result;
}

}  // namespace hoverguard
