#pragma once
// Where geometry may lie (worlds/README.md, "Limits"). Coordinates are doubles everywhere except
// in the lidar's Embree scene, which is single precision relative to the world's centre: the
// world's extent, not its distance from the origin, sets what float arithmetic still resolves.
// Georeferenced worlds 1e4..1e7 m from the origin are within these limits.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/world/world_model.h"

namespace hoverguard {

constexpr double kMaxCoordinate = 1e8;     // [m] |x|, |y|, |z| of any vertex
constexpr double kMaxWorldExtent = 1e5;    // [m] the largest side of the world's bounding box
                                           // (float steps within it <= 3.9 mm)
constexpr double kMinObjectExtent = 1e-3;  // [m] an object's largest side is at least this ...
constexpr int kMinObjectFloatSteps = 8;    // ... and at least this many float steps at the
                                           // world's half extent

// The spacing of single-precision floats at magnitude |x| [m] (2^-23 |x| rounded down to a power
// of two; the smallest normal step at 0).
double FloatStep(double x);

enum class LimitBreach { kNone, kNonFinite, kTooFar, kTooLarge, kTooSmall };

struct LimitCheck {
  LimitBreach breach = LimitBreach::kNone;
  int object = -1;     // CheckWorldLimits: the index of the object blamed
  std::string reason;  // e.g. "has a vertex at (1e+18, 0, 0) m, beyond |coordinate| <= 1e+08 m"
  bool ok() const { return breach == LimitBreach::kNone; }
};

// Every vertex finite and within kMaxCoordinate.
LimitCheck CheckVertexLimits(const std::vector<Eigen::Vector3d>& vertices_I);
// A largest side within [kMinObjectExtent, kMaxWorldExtent].
LimitCheck CheckExtentLimits(const Eigen::AlignedBox3d& bounds);
// One object by itself: both of the above.
LimitCheck CheckObjectLimits(const TriangleMesh& mesh);

// The world as a whole: its largest side within kMaxWorldExtent (blaming the object whose removal
// shrinks that side most: the lowest or the highest along it, the later in a tie), and every
// object spanning at least kMinObjectFloatSteps float steps at half the world's largest side
// (blaming the smallest).
LimitCheck CheckWorldLimits(const WorldModel& world);

}  // namespace hoverguard
