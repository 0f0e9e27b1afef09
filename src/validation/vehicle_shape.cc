#include "src/validation/vehicle_shape.h"

#include "control/parameter_checks.h"

namespace hoverguard {

VehicleShape VehicleShape::Sphere(double radius) {
  VehicleShape shape;
  shape.kind = VehicleShapeKind::kSphere;
  shape.radius = radius;
  shape.length = 0.0;
  return shape;
}

VehicleShape VehicleShape::Capsule(double radius, double length, BodyAxis axis) {
  VehicleShape shape;
  shape.kind = VehicleShapeKind::kCapsule;
  shape.radius = radius;
  shape.length = length;
  shape.axis = axis;
  return shape;
}

double VehicleShape::BoundingRadius() const {
  return kind == VehicleShapeKind::kCapsule ? radius + 0.5 * length : radius;
}

void VehicleShape::Validate(const std::string& path) const {
  RequirePositive(path + ".radius", radius);
  RequireNonNegative(path + ".length", length);
}

}  // namespace hoverguard
