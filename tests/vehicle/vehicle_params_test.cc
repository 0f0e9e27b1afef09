// Tests of src/vehicle/vehicle_params.h: defaults and validation messages (path + value).

#include "src/vehicle/vehicle_params.h"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Applies `mutate` to default parameters, validates with the default path "vehicle", and checks
// that std::invalid_argument is thrown with every expected fragment in what().
void ExpectRejected(const std::function<void(VehicleParams&)>& mutate,
                    std::initializer_list<std::string> fragments) {
  VehicleParams params;
  mutate(params);
  try {
    params.Validate();
    ADD_FAILURE() << "Validate() accepted an invalid value; expected a message containing "
                  << *fragments.begin();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(what.find(fragment), std::string::npos)
          << "message \"" << what << "\" lacks \"" << fragment << "\"";
    }
  }
}

TEST(VehicleParams, DefaultsAreTheDocumentedValues) {
  const VehicleParams p;
  EXPECT_DOUBLE_EQ(p.mass, 2.5);
  EXPECT_DOUBLE_EQ(p.inertia_diagonal.x(), 0.045);
  EXPECT_DOUBLE_EQ(p.inertia_diagonal.y(), 0.045);
  EXPECT_DOUBLE_EQ(p.inertia_diagonal.z(), 0.030);
  EXPECT_DOUBLE_EQ(p.gravity, 9.81);
  EXPECT_DOUBLE_EQ(p.aero.air_density, 1.225);
  EXPECT_DOUBLE_EQ(p.aero.drag_area, 0.04);
  EXPECT_DOUBLE_EQ(p.aero.ram_drag, 0.3);
  EXPECT_TRUE(p.limits.enabled);
  EXPECT_DOUBLE_EQ(p.limits.thrust_min, 0.0);
  EXPECT_DOUBLE_EQ(p.limits.rate_max_roll_pitch, 4.0);
  EXPECT_DOUBLE_EQ(p.limits.rate_max_yaw, 2.0);
}

TEST(VehicleParams, DefaultThrustMaxIsTwiceTheDefaultWeight) {
  const VehicleParams p;
  EXPECT_NEAR(p.limits.thrust_max, 2.0 * p.mass * p.gravity, 1e-12);
}

TEST(VehicleParams, DefaultsValidate) {
  EXPECT_NO_THROW(VehicleParams().Validate());
  EXPECT_NO_THROW(VehicleParams().Validate("some.prefix"));
  EXPECT_NO_THROW(AerodynamicParams().Validate("aero"));
  EXPECT_NO_THROW(ActuatorLimits().Validate("limits"));
}

TEST(VehicleParams, BoundaryValuesThatAreAllowedValidate) {
  VehicleParams p;
  p.aero.air_density = 0.0;  // >= 0 allowed (vacuum)
  p.aero.drag_area = 0.0;
  p.aero.ram_drag = 0.0;
  p.limits.thrust_min = 0.0;
  EXPECT_NO_THROW(p.Validate());
}

TEST(VehicleParams, NegativeMassNamesFieldAndValue) {
  ExpectRejected([](VehicleParams& p) { p.mass = -1.0; }, {"vehicle.mass", "-1"});
}

TEST(VehicleParams, MessageShowsIntegerValuedNumbersPlainly) {
  // FormatValue promises the shortest round-trip form: -10 is "-10", not "-1e+01".
  ExpectRejected([](VehicleParams& p) { p.mass = -10.0; }, {"vehicle.mass = -10:"});
  ExpectRejected([](VehicleParams& p) { p.aero.ram_drag = -200.0; },
                 {"vehicle.aero.ram_drag = -200:"});
}

TEST(VehicleParams, ZeroMassIsRejected) {
  ExpectRejected([](VehicleParams& p) { p.mass = 0.0; }, {"vehicle.mass = 0:"});
}

TEST(VehicleParams, InfiniteMassIsRejected) {
  ExpectRejected([](VehicleParams& p) { p.mass = kInf; }, {"vehicle.mass", "inf"});
}

TEST(VehicleParams, NaNInertiaNamesAxisAndValue) {
  for (int axis = 0; axis < 3; ++axis) {
    ExpectRejected([axis](VehicleParams& p) { p.inertia_diagonal[axis] = kNaN; },
                   {"vehicle.inertia_diagonal", "[" + std::to_string(axis) + "]", "nan"});
  }
}

TEST(VehicleParams, NegativeInertiaNamesAxisAndValue) {
  ExpectRejected([](VehicleParams& p) { p.inertia_diagonal[2] = -0.5; },
                 {"vehicle.inertia_diagonal", "[2]", "-0.5"});
}

TEST(VehicleParams, NonPositiveGravityIsRejected) {
  ExpectRejected([](VehicleParams& p) { p.gravity = -9.81; }, {"vehicle.gravity", "-9.81"});
}

TEST(VehicleParams, NegativeDragNamesNestedPath) {
  ExpectRejected([](VehicleParams& p) { p.aero.drag_area = -0.25; },
                 {"vehicle.aero.drag_area", "-0.25"});
  ExpectRejected([](VehicleParams& p) { p.aero.ram_drag = -3.0; },
                 {"vehicle.aero.ram_drag", "-3"});
  ExpectRejected([](VehicleParams& p) { p.aero.air_density = kNaN; },
                 {"vehicle.aero.air_density", "nan"});
}

TEST(VehicleParams, ThrustMaxNotAboveThrustMinNamesBothFields) {
  ExpectRejected(
      [](VehicleParams& p) {
        p.limits.thrust_min = 10.0;
        p.limits.thrust_max = 5.0;
      },
      {"vehicle.limits.thrust_min = 10", "vehicle.limits.thrust_max = 5"});
  ExpectRejected(
      [](VehicleParams& p) {
        p.limits.thrust_min = 7.0;
        p.limits.thrust_max = 7.0;
      },
      {"vehicle.limits.thrust_min = 7", "vehicle.limits.thrust_max = 7"});
}

TEST(VehicleParams, NegativeThrustMinIsRejected) {
  ExpectRejected([](VehicleParams& p) { p.limits.thrust_min = -2.0; },
                 {"vehicle.limits.thrust_min", "-2"});
}

TEST(VehicleParams, ZeroRateBoundIsRejected) {
  ExpectRejected([](VehicleParams& p) { p.limits.rate_max_roll_pitch = 0.0; },
                 {"vehicle.limits.rate_max_roll_pitch = 0:"});
  ExpectRejected([](VehicleParams& p) { p.limits.rate_max_yaw = 0.0; },
                 {"vehicle.limits.rate_max_yaw = 0:"});
}

TEST(VehicleParams, LimitsAreValidatedEvenWhenDisabled) {
  ExpectRejected(
      [](VehicleParams& p) {
        p.limits.enabled = false;
        p.limits.rate_max_yaw = kNaN;
      },
      {"vehicle.limits.rate_max_yaw", "nan"});
}

TEST(VehicleParams, CustomPathPrefixIsUsed) {
  VehicleParams p;
  p.mass = -1.0;
  try {
    p.Validate("scenario.drone");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.drone.mass = -1"), std::string::npos)
        << e.what();
  }
}

TEST(VehicleParams, MessageMatchesDocumentedFormat) {
  VehicleParams p;
  p.mass = -1.0;
  try {
    p.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "vehicle.mass = -1: must be finite and > 0");
  }
}

}  // namespace
}  // namespace hoverguard
