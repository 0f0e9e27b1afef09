#pragma once
// The observer seam (docs/ARCHITECTURE.md, "one loop, three seams"): what watches a run while it
// flies. The closed loop (closed_loop.h) calls each observer at every perception update, at
// every control tick and at every log tick (a control tick every stack.log_interval), with
// read-only views of the loop's state; observers never change the run (nothing they do reaches
// the loop back), so a run's verdict is the same with any observers or none (batches pass none).
// Implemented by the mission telemetry (src/mission/telemetry_recorder.h), the intervention's
// split by obstacle (src/mission/intervention_attribution.h), the lidar planes'
// scoring (src/mission/plane_scoring_observer.h) and Section V's trace
// (src/paper/trace_recorder.h). The references are valid during the call only.

#include <Eigen/Core>

#include "control/avoidance_law.h"
#include "control/velocity_controller.h"
#include "src/loop/perception.h"
#include "src/loop/run_judge.h"
#include "src/vehicle/actuator_limits.h"
#include "src/vehicle/rigid_body_dynamics.h"

namespace hoverguard {

// A perception update, as taken (before its latency).
struct PerceptionEvent {
  double t;                       // [s]
  const RigidBodyState& body;     // the pose it was taken at
  const PerceptionUpdate& update; // planes, contacts, returns (when the law needs them)
  const LidarScan* scan;          // the scan it came from, nullptr without one (oracle, wall)
};

// A control tick, after the controller and the actuator limits, before any state is stepped.
struct ControlTick {
  long k;                                   // dynamics step index (t = k dt)
  double t;                                 // [s]
  const RigidBodyState& body;
  const LawVehicleState& vehicle;           // t, p_I, x_dot, x_ddot, q_IB given to the law
  const Eigen::Vector3d& stick_I;           // the pilot's raw stick
  const AvoidanceLaw& law;
  const AvoidanceLawState& law_state;
  const LawOutput& law_output;              // the reference and the law's diagnostics
  const VelocityControllerInput& controller_input;
  const VelocityControllerOutput& command;  // controller (8)
  const SaturatedCommand& applied;          // after the actuator limits
  LogClearance measured;                    // log ticks: what the judge measured (run_judge.h);
                                            // NaN / -1 at other ticks
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void OnPerception(const PerceptionEvent&) {}
  virtual void OnControl(const ControlTick&) {}
  virtual void OnLog(const ControlTick&) {}
};

}  // namespace hoverguard
