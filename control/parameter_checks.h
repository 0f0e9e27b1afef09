#pragma once
// Parameter validation shared by every Validate(): each check throws std::invalid_argument
// with the field's path and the offending value, e.g. "controller.k1 = -1: must be > 0".

#include <string>

namespace hoverguard {

// Formats a double for error messages: shortest round-trip form, "nan", "inf".
std::string FormatValue(double value);

void RequireFinite(const std::string& path, double value);
void RequirePositive(const std::string& path, double value);     // finite and > 0
void RequireNonNegative(const std::string& path, double value);  // finite and >= 0
void RequireInRange(const std::string& path, double value, double lo, double hi);  // lo <= value <= hi
void RequireLess(const std::string& path_lo, double lo, const std::string& path_hi, double hi);

}  // namespace hoverguard
