#include "src/batch/run_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

constexpr double kTimeTolerance = 1e-9;  // [s] sample times are sums of log intervals

void RequireIncreasingTimes(const std::vector<TelemetrySample>& telemetry, const char* who) {
  for (std::size_t k = 1; k < telemetry.size(); ++k) {
    if (!(telemetry[k].t > telemetry[k - 1].t)) {
      throw std::invalid_argument(std::string(who) + ": telemetry[" + std::to_string(k) +
                                  "].t = " + FormatValue(telemetry[k].t) + ": must be > telemetry[" +
                                  std::to_string(k - 1) + "].t = " +
                                  FormatValue(telemetry[k - 1].t));
    }
  }
}

}  // namespace

StuckResult DetectStuck(const std::vector<TelemetrySample>& telemetry, const Eigen::Vector3d& goal,
                        double goal_radius, const StuckParams& params) {
  RequirePositive("StuckParams.window_s", params.window_s);
  RequireNonNegative("StuckParams.min_progress_m", params.min_progress_m);
  RequireNonNegative("StuckParams.push_mps", params.push_mps);
  RequireNonNegative("DetectStuck goal_radius", goal_radius);
  RequireIncreasingTimes(telemetry, "DetectStuck");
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
      return {true, telemetry[j].t};
    }
  }
  return {};
}

double RmsJerk(const std::vector<TelemetrySample>& telemetry) {
  RequireIncreasingTimes(telemetry, "RmsJerk");
  const std::size_t n = telemetry.size();
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const TelemetrySample &a = telemetry[k - 1], &b = telemetry[k], &c = telemetry[k + 1];
    const Eigen::Vector3d accel_before = (b.v_I - a.v_I) / (b.t - a.t);
    const Eigen::Vector3d accel_after = (c.v_I - b.v_I) / (c.t - b.t);
    sum += ((accel_after - accel_before) / (0.5 * (c.t - a.t))).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(n - 2));
}

}  // namespace hoverguard
