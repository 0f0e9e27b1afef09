#pragma once
// The vehicle's collision shape for the ground truth (ground_truth.h): a sphere or a capsule
// about the vehicle's centre (the origin of the body frame B, the point the dynamics integrate).

#include <string>

namespace hoverguard {

enum class VehicleShapeKind { kSphere, kCapsule };
enum class BodyAxis { kX, kZ };  // body x (forward) or body z (the thrust axis, down in hover)

// Sizes are assumed, like the vehicle parameters (src/vehicle/vehicle_params.h: a 0.5 m-class
// ducted fan). Default: a sphere of radius 0.35 m, which contains a 0.5 m-diameter, 0.4 m-tall
// duct (half-diagonal sqrt(0.25^2 + 0.2^2) = 0.32 m). A tail-sitter's duct is fitted more tightly
// by Capsule(0.25, 0.2, BodyAxis::kZ): 0.7 m long along the thrust axis, 0.5 m across.
struct VehicleShape {
  VehicleShapeKind kind = VehicleShapeKind::kSphere;
  double radius = 0.35;  // [m] finite, > 0: the sphere's radius, or the capsule's
  // [m] finite, >= 0 (checked for both kinds): capsule only, the distance between its two
  // hemisphere centres (the total length is length + 2 radius); a sphere ignores it.
  double length = 0.0;
  BodyAxis axis = BodyAxis::kZ;  // capsule only: the body axis its segment lies along

  static VehicleShape Sphere(double radius);
  static VehicleShape Capsule(double radius, double length, BodyAxis axis);

  // The radius of the smallest sphere about the vehicle's centre that contains the shape in
  // every orientation: radius, plus length / 2 for a capsule.
  double BoundingRadius() const;

  // Throws std::invalid_argument naming the field, e.g. "vehicle_shape.radius = 0: must be
  // finite and > 0".
  void Validate(const std::string& path = "vehicle_shape") const;
};

}  // namespace hoverguard
