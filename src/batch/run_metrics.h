#pragma once
// Per-run measures a batch computes from a run's telemetry before it drops it (batch_runner.h),
// for the paired comparison of laws (batch_summary.h, `by_law`). Pure functions of the
// TelemetrySample rows (mission_runner.h: every stack.log_interval, 50 Hz in missions).

#include <vector>

#include <Eigen/Core>

#include "src/mission/goal_status.h"
#include "src/mission/mission_runner.h"

namespace hoverguard {

// DetectStuck (StuckParams, StuckResult): src/mission/goal_status.h, where a run's goal_status is
// decided with it.

// RMS of the jerk |x^(3)| over the telemetry, from its velocity samples v_I by a second finite
// difference: with a_{k+1/2} = (v_{k+1} - v_k) / (t_{k+1} - t_k),
//   j_k = (a_{k+1/2} - a_{k-1/2}) / ((t_{k+1} - t_{k-1}) / 2),   k = 1 .. n-2,
// exact for velocities quadratic in t on any spacing ((v_{k+1} - 2 v_k + v_{k-1}) / h^2 when
// uniform), and RMS = sqrt(mean_k |j_k|^2). At 50 Hz it sees jerk below 25 Hz only (the 500 Hz
// control loop's faster content is averaged out). NaN with fewer than 3 samples. Throws
// std::invalid_argument for sample times that do not increase.
double RmsJerk(const std::vector<TelemetrySample>& telemetry);

}  // namespace hoverguard
