#pragma once
// Why a mission's goal was or was not reached (MissionResult::goal_status, summary.json's
// `goal_status`), decided once the run is over:
//   failed     the run failed (MissionResult::failure, mission_judge.h);
//   reached    |p - goal| <= goal.radius at some step;
//   collided   not reached, and the shape touched an obstacle;
//   stuck      not reached, and DetectStuck (below) found a window of no progress while the
//              stick pushed toward the goal: when, where, and the obstacles in front then;
//   timeout    not reached: the duration ran out while the vehicle still made progress;
//   no_goal    the mission has no goal (goal.enabled false).
// Pure functions of the telemetry rows (TelemetrySample, every stack.log_interval).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/mission/telemetry_sample.h"

namespace hoverguard {

enum class GoalStatus { kNoGoal, kReached, kCollided, kStuck, kTimeout, kFailed };
// "no_goal", "reached", "collided", "stuck", "timeout", "failed"
const char* GoalStatusName(GoalStatus status);

// "Stuck": no progress toward the goal for a while although the stick pushes toward it.
//   d_k = |p_I(t_k) - goal|, and the stick pushes at sample k when its component toward the goal,
//   <stick_I(t_k), (goal - p_I(t_k)) / d_k>, exceeds push_mps and d_k > goal_radius (inside the
//   goal's radius the vehicle has arrived, not stuck).
//   A window is a sample i and the first sample j with t_j >= t_i + window_s (less 1 ns, for the
//   rounding of the sample times); the run is stuck in
//   it when the stick pushes at every sample i..j and d_i - d_j < min_progress_m (over 5 s, a
//   closing speed below 0.1 m/s on average).
// The run is stuck when any window is; `time_s` is the earliest such t_j (the moment the stuck
// spell has lasted window_s), `sample` its row.
struct StuckParams {
  double window_s = 5.0;        // [s] > 0
  double min_progress_m = 0.5;  // [m] >= 0
  double push_mps = 0.1;        // [m/s] >= 0
};

struct StuckResult {
  bool stuck = false;
  double time_s = 0.0;     // [s] valid when stuck
  std::size_t sample = 0;  // telemetry row at time_s, valid when stuck
};

// Throws std::invalid_argument for parameters out of range or sample times that do not increase.
StuckResult DetectStuck(const std::vector<TelemetrySample>& telemetry, const Eigen::Vector3d& goal,
                        double goal_radius, const StuckParams& params = {});

// An obstacle in front of a stuck vehicle: within d* of its bounding sphere, its closest point
// on the goal's side (<c - p, goal - p> > 0).
struct ObstacleInFront {
  int object_id = -1;
  std::string name;
  double clearance_m = 0.0;  // [m] the bounding sphere's clearance to it
};

struct StuckReport {
  double time_s = 0.0;                             // [s] StuckResult::time_s
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();   // [m] NED, where it was then
  double goal_distance_m = 0.0;                    // [m] |p - goal| then
  std::vector<ObstacleInFront> obstacles;          // by increasing clearance, at most 5
};

}  // namespace hoverguard
