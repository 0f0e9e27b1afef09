#pragma once
// The closed loop (docs/ARCHITECTURE.md, "one loop, three seams"), once for missions
// (src/mission/mission_runner.h) and Section V (src/paper/wall_simulation.h). All rates are on
// the dynamics clock (stack.dt, RK4); at dynamics step k (t = k dt):
//   1. the judge may end the run (RunJudge::Before: a goal reached);
//   2. every perception_every steps, a perception update at the current pose (Perception),
//      shown to the observers and queued (unless it is lost: an injected blackout);
//   3. every control_every steps (a control tick): the queued updates whose time + latency (+
//      the update's own delay, an injected latency spike) has come (to within 1e-12 s) are
//      delivered to the law, in the order they were taken; every flow_every steps, when the law
//      reads the normal flow (needs().normal_flow), the perception measures it for the law's
//      FlowPlanes at the current state and the law is given it (DeliverFlow); the pilot's
//      stick (StickSource), the
//      law's reference (AvoidanceLaw::Evaluate), controller (8), the actuator limits; the
//      observers' OnControl; every log_every steps the judge's clearance and the observers'
//      OnLog; then (unless this is the last step) the force observer, the law, the controller's
//      integrator and the pilot are stepped over the control interval, and the thrust and
//      desired rates held until the next tick;
//   4. the inner rate loop and one RK4 dynamics step, then the judge (RunJudge::After).
// The flow's raycasts are timed with the control stage. The run ends after step `steps` (at
// t = steps dt) or when the judge ends it. Exceptions pass
// through (a mission makes them a failure: src/mission/mission_runner.h).
//
// The loop's whole state is LoopState: Run() from a copy (LoopState::Clone) continues exactly as
// from the original, bit for bit (tests/loop/closed_loop_test.cc).

#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "control/avoidance_law.h"
#include "control/external_force_observer.h"
#include "control/inner_rate_loop.h"
#include "control/pilot.h"
#include "control/velocity_controller.h"
#include "src/loop/perception.h"
#include "src/loop/run_judge.h"
#include "src/loop/run_observer.h"
#include "src/loop/stick_source.h"
#include "src/vehicle/flight_stack_config.h"
#include "src/vehicle/rigid_body_dynamics.h"
#include "src/vehicle/vehicle_faults.h"

namespace hoverguard {

struct LoopConfig {
  long steps = 0;             // dynamics steps: the run ends at t = steps dt
  long perception_every = 1;  // > 0: dynamics steps between perception updates
  long log_every = 1;         // > 0: a multiple of stack.control_decimation
  double latency = 0.0;       // [s] >= 0: of a perception update
  // > 0, a multiple of stack.control_decimation: dynamics steps between optical-flow
  // measurements (used when the law reads the normal flow; its perception must measure it).
  long flow_every = 1;
  bool time_stages = true;    // measure LoopTiming (wall clock, a few calls per step)
  // Injected gusts and thrust losses (src/vehicle/vehicle_faults.h; none by default): the wind
  // of each dynamics step is Wind(stack.wind_I, t) at its start (also the true F_e the
  // controller may be given, and StepMotion::gust_I), the actuator limits of each control tick
  // Limits(stack.vehicle.limits, t).
  VehicleFaults vehicle_faults;
};

// The largest sigma_i (LawOutput::sigma_max) and |x_dot_r| over the control ticks, when and
// with which plane (LawOutput::sigma_max_plane at that tick; -1 when there was none).
struct AvoidanceExtremes {
  double sigma_max = 0.0;            // [m/s]
  double sigma_max_time = NAN;       // [s] NaN when no sigma_i was ever > 0
  int sigma_max_plane = -1;
  double xdot_r_max = 0.0;           // [m/s] |x_dot_r|
  double xdot_r_max_time = NAN;
  int xdot_r_max_plane = -1;
};

// Counted by the loop over the run.
struct LoopStatistics {
  long steps = 0;                 // dynamics steps flown
  long control_ticks = 0;
  long perception_updates = 0;
  long map_rejected = 0;          // summed PerceptionUpdate::map_rejected
  long flow_updates = 0;          // optical-flow measurements (laws that read the normal flow)
  long flow_readings = 0, flow_valid_readings = 0;  // planes measured, and those seen
  double intent_sq = 0.0;         // sum over control ticks of |x_dot - raw stick|^2
  double law_planes_sum = 0.0;    // sum over control ticks of LawOutput::planes
  long intervention_ticks = 0;    // LawOutput::intervening
  long thrust_saturated_ticks = 0, rate_saturated_ticks = 0;
  long gamma_guard_ticks = 0, attitude_guard_ticks = 0;
  // The tilt and speed maxima are kept as the extremes of their monotone arguments (one acos,
  // one sqrt at the end: the same values, exactly, as the maxima of acos and sqrt):
  double min_b3_z = 1.0;          // smallest <R e3, e3> over control ticks (clamped to [-1, 1])
  double max_speed_sq = 0.0;      // [m^2/s^2] largest |x_dot|^2 over step starts (and a failed
                                  // step's end, if finite)
  AvoidanceExtremes extremes;
  // Per LoopConfig::vehicle_faults entry (sized by Initial): the dynamics steps each gust acted
  // on, and the control ticks at which each active thrust loss cut the commanded thrust.
  std::vector<long> gust_steps, thrust_loss_capped_ticks;
  double max_tilt_deg() const;    // acos(min_b3_z) in degrees
  double max_speed() const;       // [m/s] sqrt(max_speed_sq)
};

struct LoopTiming {  // [ms] wall time per stage (LoopConfig::time_stages)
  double dynamics_ms = 0, control_ms = 0, lidar_ms = 0, map_ms = 0, planes_ms = 0,
         validation_ms = 0;
};

struct LoopState {
  long k = 0;         // the next step's index (t = k dt)
  bool done = false;  // the run has ended
  RigidBodyState body;
  ActuatorInput input;                      // thrust held between ticks, torque of the inner loop
  Eigen::Vector3d omega_d_B = Eigen::Vector3d::Zero();  // desired rates held between ticks
  VelocityControllerState controller;
  ExternalForceObserverState observer;
  std::unique_ptr<AvoidanceLawState> law;
  PilotState pilot;
  std::mt19937_64 pilot_rng;
  std::deque<PerceptionUpdate> pending;     // taken, not yet delivered (latency)
  std::unique_ptr<PerceptionState> perception;
  std::unique_ptr<JudgeState> judge;
  LoopStatistics statistics;
  LoopTiming timing;

  LoopState() = default;
  LoopState(LoopState&&) = default;
  LoopState& operator=(LoopState&&) = default;
  LoopState Clone() const;  // a deep copy (the lidar chain's local map too)
};

class ClosedLoop {
 public:
  // Validates the stack and the config (std::invalid_argument naming "loop.<field>"). Every
  // part must outlive the loop.
  ClosedLoop(const FlightStackConfig& stack, const LoopConfig& config, const StickSource& pilot,
             const Perception& perception, const AvoidanceLaw& law, const RunJudge& judge);

  // At rest at `start`, hovering (thrust m g, the observer's F_hat = m g e3), the pilot's
  // generator seeded with pilot_seed; the judge's Initial (timed as validation).
  LoopState Initial(const RigidBodyState& start, std::uint64_t pilot_seed) const;

  // Flies from state.k until the run ends (state.done) or, with until >= 0, until state.k ==
  // until (a snapshot point: Run again to continue).
  void Run(LoopState& state, const std::vector<RunObserver*>& observers, long until = -1) const;

  const LoopConfig& config() const { return config_; }
  // The loop's rates for `stack`: log_every, the control ticks nearest stack.log_interval.
  static long LogEvery(const FlightStackConfig& stack);
  const FlightStackConfig& stack() const { return stack_; }

 private:
  const FlightStackConfig& stack_;
  LoopConfig config_;
  const StickSource& pilot_;
  const Perception& perception_;
  const AvoidanceLaw& law_;
  const RunJudge& judge_;
  RigidBodyDynamics dynamics_;
  VelocityController controller_;
  InnerRateLoop inner_loop_;
  ExternalForceObserver observer_;
  bool flow_;  // the law reads the normal flow
};

}  // namespace hoverguard
