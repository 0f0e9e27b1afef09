#pragma once
// A mission's judge (src/loop/run_judge.h): the goal, the failure bounds and the ground-truth
// collision monitor (collision_monitor.h), checked on the loop's dynamics clock:
//   before each step   the goal: reached when |p - goal| <= goal.radius (the run ends there with
//                      stop_at_goal);
//   at log ticks       the shape's measured clearance (CollisionMonitor::Measure), for telemetry,
//                      with its object and the ground's and other objects' clearance apart;
//   after each step    the state's bounds (RunFailure, below: the run ends, before any collision
//                      check, so a diverged state never counts as a collision), then the step's
//                      collision check; the first contact is recorded and ends the run with
//                      validation.stop_on_collision.

#include <string>

#include <Eigen/Geometry>

#include "src/loop/run_judge.h"
#include "src/mission/collision_monitor.h"
#include "src/mission/mission_config.h"

namespace hoverguard {

// Why a run is not a flight (MissionResult::completed = false):
//   diverged        a non-finite position, velocity, attitude or body rate;
//   bound_violated  |x_dot| above MaxSpeedBound(mission), or the vehicle more than
//                   failure.max_distance_m outside the box of the world, start and goal;
//   exception       something threw once the loop had started (perception, avoidance, judge).
// A mission that is invalid before the loop starts throws instead (bad input).
enum class FailureKind { kNone, kDiverged, kBoundViolated, kException };
const char* FailureKindName(FailureKind kind);  // "none", "diverged", "bound_violated", "exception"

struct RunFailure {
  FailureKind kind = FailureKind::kNone;
  double time = 0.0;     // [s] end of the step where it was found (or the step that threw)
  std::string message;   // what was out of bounds, with its values, or the exception's what()
};

struct MissionJudgeState : JudgeState {
  CollisionMonitorState monitor;
  bool goal_reached = false;
  double time_to_goal_s = -1.0;
  RunFailure failure;
  bool collided = false;
  CollisionEvent collision;  // the first contact, valid when collided
  std::unique_ptr<JudgeState> Clone() const override {
    return std::make_unique<MissionJudgeState>(*this);
  }
};

class MissionJudge : public RunJudge {
 public:
  // The monitor must outlive this object; the world's bounds are taken now.
  MissionJudge(const MissionConfig& mission, const WorldModel& world, const CollisionMonitor& monitor);

  std::unique_ptr<JudgeState> Initial(const RigidBodyState& body) const override;
  bool Before(JudgeState& state, double t, const RigidBodyState& body) const override;
  // The shape's measured clearance, its object, and the ground's and the nearest other
  // object's clearance apart, from one query (CollisionMonitor::Measure).
  LogClearance AtLog(JudgeState& state, double t, const RigidBodyState& body) const override;
  StepVerdict After(JudgeState& state, const StepMotion& step,
                    const RigidBodyState& body) const override;

 private:
  const CollisionMonitor& monitor_;
  GoalConfig goal_;
  bool stop_on_collision_;
  double max_speed_;     // [m/s] MaxSpeedBound
  double max_distance_;  // [m] failure.max_distance_m
  Eigen::AlignedBox3d box_;  // the world's bounds with the start and the goal
};

}  // namespace hoverguard
