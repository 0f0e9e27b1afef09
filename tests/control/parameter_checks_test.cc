#include "control/parameter_checks.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

std::string MessageOf(void (*check)(const std::string&, double), double value) {
  try {
    check("vehicle.mass", value);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterChecks, MessageNamesPathAndValue) {
  EXPECT_EQ(MessageOf(RequirePositive, -1.0), "vehicle.mass = -1: must be finite and > 0");
  EXPECT_EQ(MessageOf(RequirePositive, 0.0), "vehicle.mass = 0: must be finite and > 0");
  EXPECT_EQ(MessageOf(RequirePositive, std::nan("")), "vehicle.mass = nan: must be finite and > 0");
  EXPECT_EQ(MessageOf(RequireFinite, std::numeric_limits<double>::infinity()),
            "vehicle.mass = inf: must be finite");
  EXPECT_EQ(MessageOf(RequireNonNegative, -0.25), "vehicle.mass = -0.25: must be finite and >= 0");
}

TEST(ParameterChecks, AcceptsValidValues) {
  EXPECT_NO_THROW(RequirePositive("a", 1e-300));
  EXPECT_NO_THROW(RequireNonNegative("a", 0.0));
  EXPECT_NO_THROW(RequireFinite("a", -1e300));
  EXPECT_NO_THROW(RequireInRange("a", 0.5, 0.0, 1.0));
  EXPECT_NO_THROW(RequireLess("lo", 1.0, "hi", 2.0));
}

TEST(ParameterChecks, RangeAndOrderMessages) {
  try {
    RequireInRange("controller.attitude_floor", 2.0, 0.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "controller.attitude_floor = 2: must be in [0, 1]");
  }
  try {
    RequireLess("limits.thrust_min", 5.0, "limits.thrust_max", 5.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "limits.thrust_min = 5 must be < limits.thrust_max = 5");
  }
}

TEST(ParameterChecks, FormatValueRoundTrips) {
  EXPECT_EQ(FormatValue(0.1), "0.1");
  EXPECT_EQ(FormatValue(-1e-7), "-1e-07");
  EXPECT_EQ(std::stod(FormatValue(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(FormatValue(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace hoverguard
