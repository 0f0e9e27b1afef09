#include "control/parameter_checks.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace hoverguard {

std::string FormatValue(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // The shortest %g form that round-trips ("10", not "1e+01"; "1e-07", not "0.0000001").
  std::string best;
  for (int precision = 1; precision <= 17; ++precision) {
    char candidate[32];
    std::snprintf(candidate, sizeof(candidate), "%.*g", precision, value);
    if (std::strtod(candidate, nullptr) != value) continue;
    if (best.empty() || std::strlen(candidate) < best.size()) best = candidate;
  }
  return best;
}

namespace {
[[noreturn]] void Fail(const std::string& path, double value, const std::string& requirement) {
  throw std::invalid_argument(path + " = " + FormatValue(value) + ": " + requirement);
}
}  // namespace

void RequireFinite(const std::string& path, double value) {
  if (!std::isfinite(value)) Fail(path, value, "must be finite");
}

void RequirePositive(const std::string& path, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) Fail(path, value, "must be finite and > 0");
}

void RequireNonNegative(const std::string& path, double value) {
  if (!std::isfinite(value) || !(value >= 0.0)) Fail(path, value, "must be finite and >= 0");
}

void RequireInRange(const std::string& path, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    Fail(path, value, "must be in [" + FormatValue(lo) + ", " + FormatValue(hi) + "]");
  }
}

void RequireLess(const std::string& path_lo, double lo, const std::string& path_hi, double hi) {
  if (!(lo < hi)) {
    throw std::invalid_argument(path_lo + " = " + FormatValue(lo) + " must be < " + path_hi + " = " +
                                FormatValue(hi));
  }
}

}  // namespace hoverguard
