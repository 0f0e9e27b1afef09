#include "src/validation/skip_rule.h"

#include <cmath>
#include <limits>

#include "control/parameter_checks.h"

namespace hoverguard {

bool CanSkipCollisionCheck(double last_clearance, double v_max, double elapsed) {
  RequireNonNegative("v_max", v_max);
  RequireNonNegative("elapsed", elapsed);
  if (!(last_clearance > 0.0)) return false;  // also NaN
  return last_clearance > v_max * elapsed;
}

double SkippableTime(double last_clearance, double v_max) {
  RequireNonNegative("v_max", v_max);
  if (!(last_clearance > 0.0)) return 0.0;
  if (v_max == 0.0) return std::numeric_limits<double>::infinity();
  return last_clearance / v_max;
}

}  // namespace hoverguard
