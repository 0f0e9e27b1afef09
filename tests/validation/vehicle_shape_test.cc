// Tests of src/validation/vehicle_shape.h: validation messages and the bounding radius.

#include "src/validation/vehicle_shape.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

std::string ValidationMessage(const VehicleShape& shape, const std::string& path = "vehicle_shape") {
  try {
    shape.Validate(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleShape, DefaultsAndFactoriesAreValid) {
  EXPECT_EQ(ValidationMessage(VehicleShape{}), "");
  EXPECT_EQ(ValidationMessage(VehicleShape::Sphere(0.2)), "");
  EXPECT_EQ(ValidationMessage(VehicleShape::Capsule(0.25, 0.2, BodyAxis::kZ)), "");
  EXPECT_EQ(ValidationMessage(VehicleShape::Capsule(0.25, 0.0, BodyAxis::kX)), "");
}

TEST(VehicleShape, NonPositiveOrNonFiniteRadiusIsRefusedWithFieldAndValue) {
  EXPECT_EQ(ValidationMessage(VehicleShape::Sphere(0.0)),
            "vehicle_shape.radius = 0: must be finite and > 0");
  EXPECT_EQ(ValidationMessage(VehicleShape::Capsule(-0.3, 1, BodyAxis::kX)),
            "vehicle_shape.radius = -0.3: must be finite and > 0");
  EXPECT_EQ(ValidationMessage(VehicleShape::Sphere(NAN)), "vehicle_shape.radius = nan: must be finite and > 0");
  EXPECT_EQ(ValidationMessage(VehicleShape::Sphere(INFINITY), "run.shape"),
            "run.shape.radius = inf: must be finite and > 0");
}

TEST(VehicleShape, NegativeOrNonFiniteLengthIsRefusedWithFieldAndValue) {
  EXPECT_EQ(ValidationMessage(VehicleShape::Capsule(0.2, -0.1, BodyAxis::kZ)),
            "vehicle_shape.length = -0.1: must be finite and >= 0");
  EXPECT_EQ(ValidationMessage(VehicleShape::Capsule(0.2, INFINITY, BodyAxis::kZ)),
            "vehicle_shape.length = inf: must be finite and >= 0");
  VehicleShape sphere = VehicleShape::Sphere(0.2);
  sphere.length = -1;  // ignored by a sphere, but never silently accepted
  EXPECT_EQ(ValidationMessage(sphere), "vehicle_shape.length = -1: must be finite and >= 0");
}

TEST(VehicleShape, BoundingRadiusIsRadiusPlusHalfTheCapsuleSegment) {
  EXPECT_EQ(VehicleShape::Sphere(0.3).BoundingRadius(), 0.3);
  EXPECT_EQ(VehicleShape::Capsule(0.25, 0.2, BodyAxis::kZ).BoundingRadius(), 0.35);
  EXPECT_EQ(VehicleShape::Capsule(0.1, 1.0, BodyAxis::kX).BoundingRadius(), 0.6);
  VehicleShape sphere = VehicleShape::Sphere(0.3);
  sphere.length = 5.0;  // a sphere ignores length
  EXPECT_EQ(sphere.BoundingRadius(), 0.3);
}

}  // namespace
}  // namespace hoverguard
