#include "src/batch/run_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {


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
