#include "src/mission/mission_judge.h"

#include <cmath>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

std::string FormatVector(const Eigen::Vector3d& v) {
  return "(" + FormatValue(v.x()) + ", " + FormatValue(v.y()) + ", " + FormatValue(v.z()) + ")";
}

// The state's physical bounds (RunFailure): kNone when it is within them.
RunFailure CheckState(const RigidBodyState& body, double t, double max_speed,
                      const Eigen::AlignedBox3d& box, double max_distance) {
  RunFailure failure;
  failure.time = t;
  const Eigen::Vector3d v = body.VelocityInertial();
  if (!body.p_I.allFinite() || !body.v_B.allFinite() || !body.q_IB.coeffs().allFinite() ||
      !body.w_B.allFinite() || !std::isfinite(v.norm())) {  // |v| = inf: overflowed
    failure.kind = FailureKind::kDiverged;
    failure.message = "the state is not finite: p_I = " + FormatVector(body.p_I) + ", v_B = " +
                      FormatVector(body.v_B) + ", w_B = " + FormatVector(body.w_B) +
                      ", |x_dot| = " + FormatValue(v.norm());
  } else if (v.norm() > max_speed) {
    failure.kind = FailureKind::kBoundViolated;
    failure.message = "speed " + FormatValue(v.norm()) + " m/s > the bound " +
                      FormatValue(max_speed) + " m/s (failure.max_speed_mps) at p_I = " +
                      FormatVector(body.p_I);
  } else if (box.exteriorDistance(body.p_I) > max_distance) {
    failure.kind = FailureKind::kBoundViolated;
    failure.message = "p_I = " + FormatVector(body.p_I) + " is " +
                      FormatValue(box.exteriorDistance(body.p_I)) +
                      " m outside the world's bounds (failure.max_distance_m = " +
                      FormatValue(max_distance) + ")";
  }
  return failure;
}

// Whether the state is within CheckState's bounds (the per-step fast path: no RunFailure built).
bool WithinBounds(const RigidBodyState& body, double max_speed, const Eigen::AlignedBox3d& box,
                  double max_distance) {
  const double speed = body.VelocityInertial().norm();
  return body.p_I.allFinite() && body.v_B.allFinite() && body.q_IB.coeffs().allFinite() &&
         body.w_B.allFinite() && std::isfinite(speed) && !(speed > max_speed) &&
         !(box.exteriorDistance(body.p_I) > max_distance);
}

}  // namespace

const char* FailureKindName(FailureKind kind) {
  switch (kind) {
    case FailureKind::kNone: return "none";
    case FailureKind::kDiverged: return "diverged";
    case FailureKind::kBoundViolated: return "bound_violated";
    case FailureKind::kException: return "exception";
  }
  return "none";
}

MissionJudge::MissionJudge(const MissionConfig& mission, const WorldModel& world,
                           const CollisionMonitor& monitor)
    : monitor_(monitor),
      goal_(mission.goal),
      stop_on_collision_(mission.validation.stop_on_collision),
      max_speed_(MaxSpeedBound(mission)),
      max_distance_(mission.failure.max_distance_m),
      box_(world.Bounds()) {
  box_.extend(mission.start.p_I);
  if (goal_.enabled) box_.extend(goal_.p_I);
}

std::unique_ptr<JudgeState> MissionJudge::Initial(const RigidBodyState& body) const {
  auto state = std::make_unique<MissionJudgeState>();
  monitor_.Measure(&state->monitor, 0.0, body.p_I, body.q_IB);
  return state;
}

bool MissionJudge::Before(JudgeState& state, double t, const RigidBodyState& body) const {
  MissionJudgeState& s = static_cast<MissionJudgeState&>(state);
  if (goal_.enabled && !s.goal_reached && (body.p_I - goal_.p_I).norm() <= goal_.radius) {
    s.goal_reached = true;
    s.time_to_goal_s = t;
    return goal_.stop_at_goal;
  }
  return false;
}

LogClearance MissionJudge::AtLog(JudgeState& state, double t, const RigidBodyState& body) const {
  LogClearance log;
  log.clearance =
      monitor_.Measure(&static_cast<MissionJudgeState&>(state).monitor, t, body.p_I, body.q_IB, &log);
  return log;
}

StepVerdict MissionJudge::After(JudgeState& state, const StepMotion& step,
                                const RigidBodyState& body) const {
  MissionJudgeState& s = static_cast<MissionJudgeState&>(state);
  // Before the collision check. A failure ends the run, so s.failure is kNone here: only its time moves.
  if (WithinBounds(body, max_speed_, box_, max_distance_)) {
    s.failure.time = step.t;
  } else {
    s.failure = CheckState(body, step.t, max_speed_, box_, max_distance_);
    if (s.failure.kind != FailureKind::kNone) return StepVerdict::kFailed;
  }
  CollisionEvent event;
  const bool hit = monitor_.CheckStep(&s.monitor, step, &event);
  if (hit && !s.collided) {
    s.collided = true;
    s.collision = event;
    if (stop_on_collision_) return StepVerdict::kStop;
  }
  return StepVerdict::kContinue;
}

}  // namespace hoverguard
