#pragma once
// Per-run measures a batch computes from a run's telemetry before it drops it (batch_runner.h),
// for the paired comparison of laws (batch_summary.h, `by_law`). Pure functions of the
// TelemetrySample rows (mission_runner.h: every stack.log_interval, 50 Hz in missions).

#include <vector>

#include <Eigen/Core>

#include "src/mission/mission_runner.h"

namespace hoverguard {

// "Stuck": no progress toward the goal for a while although the stick pushes toward it.
//   d_k = |p_I(t_k) - goal|, and the stick pushes at sample k when its component toward the goal,
//   <stick_I(t_k), (goal - p_I(t_k)) / d_k>, exceeds push_mps and d_k > goal_radius (inside the
//   goal's radius the vehicle has arrived, not stuck).
//   A window is a sample i and the first sample j with t_j >= t_i + window_s (less 1 ns, for the
//   rounding of the sample times); the run is stuck in
//   it when the stick pushes at every sample i..j and d_i - d_j < min_progress_m (over 5 s, a
//   closing speed below 0.1 m/s on average).
// The run is stuck when any window is; `time_s` is the earliest such t_j (the moment the stuck
// spell has lasted window_s).
struct StuckParams {
  double window_s = 5.0;        // [s] > 0
  double min_progress_m = 0.5;  // [m] >= 0
  double push_mps = 0.1;        // [m/s] >= 0
};

struct StuckResult {
  bool stuck = false;
  double time_s = 0.0;  // [s] valid when stuck
};

// Throws std::invalid_argument for parameters out of range or sample times that do not increase.
StuckResult DetectStuck(const std::vector<TelemetrySample>& telemetry, const Eigen::Vector3d& goal,
                        double goal_radius, const StuckParams& params = {});

// RMS of the jerk |x^(3)| over the telemetry, from its velocity samples v_I by a second finite
// difference: with a_{k+1/2} = (v_{k+1} - v_k) / (t_{k+1} - t_k),
//   j_k = (a_{k+1/2} - a_{k-1/2}) / ((t_{k+1} - t_{k-1}) / 2),   k = 1 .. n-2,
// exact for velocities quadratic in t on any spacing ((v_{k+1} - 2 v_k + v_{k-1}) / h^2 when
// uniform), and RMS = sqrt(mean_k |j_k|^2). At 50 Hz it sees jerk below 25 Hz only (the 500 Hz
// control loop's faster content is averaged out). NaN with fewer than 3 samples. Throws
// std::invalid_argument for sample times that do not increase.
double RmsJerk(const std::vector<TelemetrySample>& telemetry);

}  // namespace hoverguard
