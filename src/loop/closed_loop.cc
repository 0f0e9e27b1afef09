#include "src/loop/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/parameter_checks.h"
#include "src/vehicle/actuator_limits.h"
#include "src/vehicle/controller_input.h"

namespace hoverguard {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Records a new largest sigma_i or |x_dot_r| (AvoidanceExtremes).
void TrackExtremes(const LawOutput& out, double t, AvoidanceExtremes* e) {
  const double xdot_r = out.reference.xdot.norm();
  if (out.sigma_max > e->sigma_max) {
    e->sigma_max = out.sigma_max;
    e->sigma_max_time = t;
    e->sigma_max_plane = out.sigma_max_plane;
  }
  if (xdot_r > e->xdot_r_max || std::isnan(e->xdot_r_max_time)) {
    e->xdot_r_max = xdot_r;
    e->xdot_r_max_time = t;
    e->xdot_r_max_plane = out.sigma_max_plane;
  }
}

}  // namespace

double LoopStatistics::max_tilt_deg() const { return std::acos(min_b3_z) * 180.0 / M_PI; }
double LoopStatistics::max_speed() const { return std::sqrt(max_speed_sq); }

LoopState LoopState::Clone() const {
  LoopState copy;
  copy.k = k;
  copy.done = done;
  copy.body = body;
  copy.input = input;
  copy.omega_d_B = omega_d_B;
  copy.controller = controller;
  copy.observer = observer;
  copy.law = law ? law->Clone() : nullptr;
  copy.pilot = pilot;
  copy.pilot_rng = pilot_rng;
  copy.pending = pending;
  copy.perception = perception ? perception->Clone() : nullptr;
  copy.judge = judge ? judge->Clone() : nullptr;
  copy.statistics = statistics;
  copy.timing = timing;
  return copy;
}

ClosedLoop::ClosedLoop(const FlightStackConfig& stack, const LoopConfig& config,
                       const StickSource& pilot, const Perception& perception,
                       const AvoidanceLaw& law, const RunJudge& judge)
    : stack_((stack.Validate(), stack)),
      config_(config),
      pilot_(pilot),
      perception_(perception),
      law_(law),
      judge_(judge),
      dynamics_(stack.vehicle),
      controller_(stack.controller),
      inner_loop_(stack.inner_loop),
      observer_(stack.observer),
      flow_(law.needs().normal_flow) {
  if (law.needs().returns && !perception.CanDeliverReturns()) {
    throw std::invalid_argument("loop: law " + law.name() + " reads the scan's returns; perception " +
                                perception.name() + " cannot deliver them");
  }
  if (config.steps < 0) {
    throw std::invalid_argument("loop.steps = " + std::to_string(config.steps) + ": must be >= 0");
  }
  if (config.perception_every < 1) {
    throw std::invalid_argument("loop.perception_every = " +
                                std::to_string(config.perception_every) + ": must be >= 1");
  }
  if (config.log_every < 1 || config.log_every % stack.control_decimation != 0) {
    throw std::invalid_argument("loop.log_every = " + std::to_string(config.log_every) +
                                ": must be a positive multiple of stack.control_decimation = " +
                                std::to_string(stack.control_decimation));
  }
  RequireNonNegative("loop.latency", config.latency);
  if (flow_ && !perception.MeasuresFlow()) {
    throw std::invalid_argument("loop: law " + law.name() + " reads the optical flow; perception " +
                                perception.name() + " does not measure it");
  }
  if (!flow_ && perception.MeasuresFlow()) {
    throw std::invalid_argument("loop: perception " + perception.name() +
                                " measures the optical flow; law " + law.name() + " does not read it");
  }
  if (flow_ && (config.flow_every < 1 || config.flow_every % stack.control_decimation != 0)) {
    throw std::invalid_argument("loop.flow_every = " + std::to_string(config.flow_every) +
                                ": must be a positive multiple of stack.control_decimation = " +
                                std::to_string(stack.control_decimation));
  }
}

long ClosedLoop::LogEvery(const FlightStackConfig& stack) {
  const double dt_control = stack.dt * stack.control_decimation;
  return std::max(1L, std::lround(stack.log_interval / dt_control)) * stack.control_decimation;
}

NormalFlowUpdate Perception::MeasureFlow(PerceptionState&, double, const Eigen::Vector3d&,
                                         const Eigen::Quaterniond&, const Eigen::Vector3d&,
                                         const std::vector<Plane>&) const {
  throw std::logic_error("perception " + name() + " does not measure the optical flow");
}

LoopState ClosedLoop::Initial(const RigidBodyState& start, std::uint64_t pilot_seed) const {
  LoopState s;
  s.body = start;
  s.input = {stack_.vehicle.mass * stack_.vehicle.gravity, Eigen::Vector3d::Zero()};
  s.observer.xdot_hat = start.VelocityInertial();
  s.observer.F_hat = stack_.observer.mass * stack_.vehicle.gravity * Eigen::Vector3d::UnitZ();
  LawVehicleState vehicle;
  vehicle.p_I = start.p_I;
  vehicle.xdot_I = start.VelocityInertial();
  vehicle.q_IB = start.q_IB;
  s.law = law_.Initial(vehicle);
  s.pilot_rng.seed(pilot_seed);
  s.perception = perception_.Initial();
  s.statistics.gust_steps.assign(config_.vehicle_faults.gusts.size(), 0);
  s.statistics.thrust_loss_capped_ticks.assign(config_.vehicle_faults.thrust_losses.size(), 0);
  const Clock::time_point a = Clock::now();
  s.judge = judge_.Initial(start);
  if (config_.time_stages) s.timing.validation_ms += Ms(a, Clock::now());
  return s;
}

void ClosedLoop::Run(LoopState& s, const std::vector<RunObserver*>& observers, long until) const {
  const double dt = stack_.dt;
  const long control_every = stack_.control_decimation;
  const double dt_control = dt * control_every;
  const long steps = config_.steps;
  const bool timed = config_.time_stages;
  const VehicleFaults& faults = config_.vehicle_faults;
  const bool vehicle_faults = !faults.empty();
  const auto now = [timed] { return timed ? Clock::now() : Clock::time_point(); };
  LoopStatistics& stats = s.statistics;
  LoopTiming& timing = s.timing;
  RigidBodyState& body = s.body;
  // Stage timing chains its clock reads: each stage runs from the previous one's end (`mark`),
  // so a dynamics step costs two reads, a control tick two more; the judge's Before and the
  // step's set-up (a few ns) fall into the stage after them. Observers and perception are
  // bracketed apart (their stages are timed inside them).
  Clock::time_point mark = now();

  while (!s.done && (until < 0 || s.k < until)) {
    const long k = s.k;
    const double t = k * dt;
    const Eigen::Vector3d xdot = body.VelocityInertial();
    // The step's wind: the mission's, plus the injected gusts active at its start.
    const Eigen::Vector3d wind = vehicle_faults ? faults.Wind(stack_.wind_I, t) : stack_.wind_I;
    stats.max_speed_sq = std::max(stats.max_speed_sq, xdot.squaredNorm());
    if (judge_.Before(*s.judge, t, body)) {
      s.done = true;
      break;
    }

    // Perception: take a measurement now; it is delivered once its latency has passed.
    if (k % config_.perception_every == 0) {
      PerceptionUpdate update = perception_.Update(*s.perception, t, body.p_I, body.q_IB);
      if (!update.lost) {  // an injected blackout loses the update (src/loop/perception.h)
        timing.lidar_ms += update.lidar_ms;
        timing.map_ms += update.map_ms;
        timing.planes_ms += update.planes_ms;
        if (!observers.empty()) {
          const PerceptionEvent event{t, body, update, perception_.LastScan(*s.perception)};
          for (RunObserver* o : observers) o->OnPerception(event);
        }
        stats.map_rejected += static_cast<long>(update.map_rejected);
        ++stats.perception_updates;
        s.pending.push_back(std::move(update));
      }
      mark = now();
    }

    if (k % control_every == 0) {
      const Clock::time_point a = mark;
      const Eigen::Vector3d xddot = dynamics_.AccelerationInertial(body, s.input, wind);
      LawVehicleState vehicle;
      vehicle.t = t;
      vehicle.p_I = body.p_I;
      vehicle.xdot_I = xdot;
      vehicle.xddot_I = xddot;
      vehicle.q_IB = body.q_IB;
      while (!s.pending.empty() &&
             s.pending.front().time + config_.latency + s.pending.front().delay <= t + 1e-12) {
        law_.Deliver(*s.law, s.pending.front(), vehicle);
        s.pending.pop_front();
      }
      if (flow_ && k % config_.flow_every == 0) {  // Section IV: phi_perp per plane, measured now
        const NormalFlowUpdate flow = perception_.MeasureFlow(*s.perception, t, body.p_I, body.q_IB,
                                                              xdot, law_.FlowPlanes(*s.law));
        ++stats.flow_updates;
        stats.flow_readings += static_cast<long>(flow.readings.size());
        for (const NormalFlowReading& r : flow.readings) stats.flow_valid_readings += r.valid;
        law_.DeliverFlow(*s.law, flow);
      }
      const Eigen::Vector3d stick = pilot_.Stick(s.pilot, t, body);
      const LawOutput out = law_.Evaluate(*s.law, stick, vehicle);
      TrackExtremes(out, t, &stats.extremes);
      const VelocityControllerInput in =
          ControllerInput(stack_, body, xddot, s.observer, out.reference, wind);
      const VelocityControllerOutput command = controller_.Compute(s.controller, in);
      const SaturatedCommand applied = ApplyActuatorLimits(
          vehicle_faults ? faults.Limits(stack_.vehicle.limits, t) : stack_.vehicle.limits,
          command.thrust, command.omega_d_B);
      for (std::size_t i = 0; i < faults.thrust_losses.size(); ++i) {
        const ThrustLoss& loss = faults.thrust_losses[i];
        if (FaultIntervalContains(loss.start_s, loss.duration_s, t) &&
            command.thrust > applied.thrust && applied.thrust < stack_.vehicle.limits.thrust_max) {
          ++stats.thrust_loss_capped_ticks[i];  // the lowered limit cut this tick's thrust
        }
      }

      ++stats.control_ticks;
      stats.intent_sq += (xdot - stick).squaredNorm();
      stats.law_planes_sum += static_cast<double>(out.planes);
      stats.intervention_ticks += out.intervening;
      stats.thrust_saturated_ticks += applied.thrust_saturated;
      stats.rate_saturated_ticks += applied.rate_saturated;
      stats.gamma_guard_ticks += command.gamma_guard_active;
      stats.attitude_guard_ticks += command.attitude_guard_active;
      const Eigen::Vector3d b3 = body.q_IB * Eigen::Vector3d::UnitZ();
      stats.min_b3_z = std::min(stats.min_b3_z, std::clamp(b3.z(), -1.0, 1.0));
      const Clock::time_point control_end = now();
      if (timed) timing.control_ms += Ms(a, control_end);

      ControlTick tick{k,  t,   body,    vehicle, stick,   law_,
                       *s.law, out, in, command, applied, LogClearance{}};
      for (RunObserver* o : observers) o->OnControl(tick);
      Clock::time_point resume = control_end;
      if (k % config_.log_every == 0) {
        const Clock::time_point b = observers.empty() ? control_end : now();
        tick.measured = judge_.AtLog(*s.judge, t, body);
        resume = now();
        if (timed) timing.validation_ms += Ms(b, resume);
        for (RunObserver* o : observers) o->OnLog(tick);
      }
      if (k == steps) {
        s.done = true;
        break;
      }

      const Clock::time_point c = observers.empty() ? resume : now();
      s.observer = observer_.Step(s.observer, xdot, body.q_IB, applied.thrust, dt_control);
      law_.Step(*s.law, stick, vehicle, out, dt_control);
      s.controller = VelocityController::Step(s.controller, command, dt_control);
      pilot_.Step(s.pilot, s.pilot_rng, dt_control);
      s.input.thrust = applied.thrust;
      s.omega_d_B = applied.omega_d_B;
      mark = now();
      if (timed) timing.control_ms += Ms(c, mark);
    }
    if (k == steps) {
      s.done = true;
      break;
    }

    const Clock::time_point a = mark;
    StepMotion motion;
    motion.p0_I = body.p_I;
    motion.v0_I = xdot;
    motion.thrust = s.input.thrust;
    if (vehicle_faults) {
      motion.gust_I = faults.Wind(Eigen::Vector3d::Zero(), t);
      for (std::size_t i = 0; i < faults.gusts.size(); ++i) {
        const WindGust& g = faults.gusts[i];
        stats.gust_steps[i] += FaultIntervalContains(g.start_s, g.duration_s, t);
      }
    }
    s.input.torque_B = inner_loop_.Compute(body.w_B, s.omega_d_B);  // at the dynamics rate
    motion.w0_B = body.w_B;
    motion.torque_B = s.input.torque_B;
    body = dynamics_.Step(body, s.input, wind, dt);
    ++stats.steps;
    const Clock::time_point b = now();
    if (timed) timing.dynamics_ms += Ms(a, b);
    motion.t = (k + 1) * dt;
    motion.dt = dt;
    motion.p1_I = body.p_I;
    motion.q1_IB = body.q_IB;
    const StepVerdict verdict = judge_.After(*s.judge, motion, body);
    mark = now();
    if (timed) timing.validation_ms += Ms(b, mark);
    s.k = k + 1;
    if (verdict == StepVerdict::kFailed) {
      const double speed_sq = body.VelocityInertial().squaredNorm();
      if (std::isfinite(speed_sq)) stats.max_speed_sq = std::max(stats.max_speed_sq, speed_sq);
    }
    if (verdict != StepVerdict::kContinue) s.done = true;
  }
}

}  // namespace hoverguard
