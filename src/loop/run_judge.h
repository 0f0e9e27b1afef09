#pragma once
// What a run is judged by, step by step: the closed loop (closed_loop.h) asks it before each
// dynamics step whether the run ends there (a goal reached), at log ticks for a measured
// clearance, and after each step whether the run ends (a collision, a failure). A mission's
// judge is its goal, its failure bounds and the ground-truth collision monitor
// (src/mission/mission_judge.h); Section V's is the distance to its wall
// (src/paper/wall_judge.h). Its state is part of the loop's (LoopState), copied for a snapshot.

#include <limits>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/vehicle/rigid_body_dynamics.h"

namespace hoverguard {

// One dynamics step, as the loop knows it.
struct StepMotion {
  double t = 0.0;   // [s] time at the step's end
  double dt = 0.0;  // [s] > 0, its length
  Eigen::Vector3d p0_I = Eigen::Vector3d::Zero();  // centre at the start [m]
  Eigen::Vector3d v0_I = Eigen::Vector3d::Zero();  // its velocity at the start [m/s]
  Eigen::Vector3d p1_I = Eigen::Vector3d::Zero();  // centre at the end [m]
  Eigen::Quaterniond q1_IB = Eigen::Quaterniond::Identity();  // attitude at the end
  double thrust = 0.0;  // [N] the thrust applied over the step (ActuatorInput::thrust)
  Eigen::Vector3d w0_B = Eigen::Vector3d::Zero();      // angular velocity at the start [rad/s]
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();  // torque held over the step [N m]
  // [m/s] wind beyond the stack's constant wind_I over the step: injected gusts
  // (src/vehicle/vehicle_faults.h), zero otherwise.
  Eigen::Vector3d gust_I = Eigen::Vector3d::Zero();
};

// What the judge measured at a log tick, for the observers (telemetry.csv's clearance columns).
// NaN and -1: not measured, or nothing within the judge's reach.
struct LogClearance {
  double clearance = std::numeric_limits<double>::quiet_NaN();  // [m] the shape's (the judge's)
  int nearest_id = -1;  // WorldObject::id the clearance is measured to (may be the ground)
  // [m] the bounding sphere's clearance to the ground (ground and heightfield sheets) and to the
  // nearest other object, apart (a mission's judge: collision_monitor.h)
  double ground = std::numeric_limits<double>::quiet_NaN();
  double obstacle = std::numeric_limits<double>::quiet_NaN();
  int obstacle_id = -1;  // the object `obstacle` is measured to
};

enum class StepVerdict {
  kContinue,
  kStop,    // the run ends after this step (a collision with stop_on_collision)
  kFailed,  // the run ends: the state is not a flight (the loop records its speed if finite)
};

class JudgeState {
 public:
  virtual ~JudgeState() = default;
  virtual std::unique_ptr<JudgeState> Clone() const = 0;
};

class RunJudge {
 public:
  virtual ~RunJudge() = default;
  virtual std::unique_ptr<JudgeState> Initial(const RigidBodyState& body) const = 0;  // t = 0
  // At the start of the step at time t, before perception and control: true ends the run here.
  virtual bool Before(JudgeState& state, double t, const RigidBodyState& body) const = 0;
  // At a log tick: the clearance given to the observers (NaN when the judge measures none).
  virtual LogClearance AtLog(JudgeState&, double, const RigidBodyState&) const { return {}; }
  // After the step `step`, the body now `body`.
  virtual StepVerdict After(JudgeState& state, const StepMotion& step,
                            const RigidBodyState& body) const = 0;
};

}  // namespace hoverguard
