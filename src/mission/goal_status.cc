#include "src/mission/goal_status.h"

#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

constexpr double kTimeTolerance = 1e-9;  // [s] sample times are sums of log intervals

}  // namespace

const char* GoalStatusName(GoalStatus status) {
  switch (status) {
    case GoalStatus::kNoGoal: return "no_goal";
    case GoalStatus::kReached: return "reached";
    case GoalStatus::kCollided: return "collided";
    case GoalStatus::kStuck: return "stuck";
    case GoalStatus::kTimeout: return "timeout";
    case GoalStatus::kFailed: return "failed";
  }
  return "no_goal";
}

StuckResult DetectStuck(const std::vector<TelemetrySample>& telemetry, const Eigen::Vector3d& goal,
                        double goal_radius, const StuckParams& params) {
  RequirePositive("StuckParams.window_s", params.window_s);
  RequireNonNegative("StuckParams.min_progress_m", params.min_progress_m);
  RequireNonNegative("StuckParams.push_mps", params.push_mps);
  RequireNonNegative("DetectStuck goal_radius", goal_radius);
  for (std::size_t k = 1; k < telemetry.size(); ++k) {
    if (!(telemetry[k].t > telemetry[k - 1].t)) {
      throw std::invalid_argument("DetectStuck: telemetry[" + std::to_string(k) + "].t = " +
                                  FormatValue(telemetry[k].t) + ": must be > telemetry[" +
                                  std::to_string(k - 1) + "].t = " + FormatValue(telemetry[k - 1].t));
    }
  }
  const std::size_t n = telemetry.size();
  std::vector<double> d(n);
  // first_not_pushing[k]: the first sample >= k where the stick does not push (n when none).
  std::vector<std::size_t> first_not_pushing(n + 1, n);
  for (std::size_t k = n; k-- > 0;) {
    const TelemetrySample& s = telemetry[k];
    const Eigen::Vector3d to_goal = goal - s.p_I;
    d[k] = to_goal.norm();
    const bool pushing = d[k] > goal_radius && s.stick_I.dot(to_goal) > params.push_mps * d[k];
    first_not_pushing[k] = pushing ? first_not_pushing[k + 1] : k;
  }
  // j(i) does not decrease with i, so the first stuck window (by i) ends the earliest.
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (j < i) j = i;
    while (j < n && telemetry[j].t < telemetry[i].t + params.window_s - kTimeTolerance) ++j;
    if (j == n) break;  // no window of full length starts here or later
    if (first_not_pushing[i] > j && d[i] - d[j] < params.min_progress_m) {
      return {true, telemetry[j].t, j};
    }
  }
  return {};
}

}  // namespace hoverguard
