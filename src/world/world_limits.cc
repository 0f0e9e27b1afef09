#include "src/world/world_limits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

std::string Point(const Eigen::Vector3d& p) {
  return "(" + FormatValue(p.x()) + ", " + FormatValue(p.y()) + ", " + FormatValue(p.z()) + ")";
}

double LargestSide(const Eigen::AlignedBox3d& box) { return box.isEmpty() ? 0.0 : box.sizes().maxCoeff(); }

}  // namespace

double FloatStep(double x) {
  const double a = std::abs(x);
  if (a < static_cast<double>(std::numeric_limits<float>::min())) {
    return static_cast<double>(std::numeric_limits<float>::denorm_min());
  }
  int exponent = 0;
  std::frexp(a, &exponent);  // a = m 2^exponent, m in [0.5, 1)
  return std::ldexp(1.0, exponent - 1 - 23);
}

LimitCheck CheckVertexLimits(const std::vector<Eigen::Vector3d>& vertices_I) {
  LimitCheck check;
  for (const Eigen::Vector3d& v : vertices_I) {
    if (!v.allFinite()) {
      check.breach = LimitBreach::kNonFinite;
      check.reason = "a vertex at " + Point(v) + " m is not finite";
      return check;
    }
    if (v.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      check.breach = LimitBreach::kTooFar;
      check.reason = "a vertex at " + Point(v) + " m lies beyond |coordinate| <= " +
                     FormatValue(kMaxCoordinate) + " m";
      return check;
    }
  }
  return check;
}

LimitCheck CheckExtentLimits(const Eigen::AlignedBox3d& bounds) {
  LimitCheck check;
  const double side = LargestSide(bounds);
  if (side > kMaxWorldExtent) {
    check.breach = LimitBreach::kTooLarge;
    check.reason = "it spans " + FormatValue(side) + " m, more than a world's limit of " +
                   FormatValue(kMaxWorldExtent) + " m";
  } else if (side < kMinObjectExtent) {
    check.breach = LimitBreach::kTooSmall;
    check.reason = "it spans " + FormatValue(side) + " m, less than the least object size " +
                   FormatValue(kMinObjectExtent) + " m (it would vanish)";
  }
  return check;
}

LimitCheck CheckObjectLimits(const TriangleMesh& mesh) {
  const LimitCheck vertices = CheckVertexLimits(mesh.vertices_I);
  return vertices.ok() ? CheckExtentLimits(mesh.Bounds()) : vertices;
}

LimitCheck CheckWorldLimits(const WorldModel& world) {
  LimitCheck check;
  if (world.objects.empty()) return check;
  const Eigen::AlignedBox3d bounds = world.Bounds();
  const double side = LargestSide(bounds);
  if (side > kMaxWorldExtent) {
    // Blame the object farthest from the median of the objects' centres.
    Eigen::Vector3d median;
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<double> c;
      for (const WorldObject& o : world.objects) c.push_back(o.mesh.Bounds().center()[axis]);
      std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
      median[axis] = c[c.size() / 2];
    }
    double farthest = -1;
    for (std::size_t k = 0; k < world.objects.size(); ++k) {
      const Eigen::AlignedBox3d b = world.objects[k].mesh.Bounds();
      const double d = std::max((b.min() - median).cwiseAbs().maxCoeff(),
                                (b.max() - median).cwiseAbs().maxCoeff());
      if (d > farthest) {
        farthest = d;
        check.object = static_cast<int>(k);
      }
    }
    check.breach = LimitBreach::kTooFar;
    check.reason = "the world spans " + FormatValue(side) + " m, more than the limit of " +
                   FormatValue(kMaxWorldExtent) + " m: object '" + world.objects[check.object].name +
                   "' reaches " + FormatValue(farthest) + " m from the median of the objects' centres " +
                   Point(median) + " m";
    return check;
  }
  const double step = FloatStep(0.5 * side);
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < world.objects.size(); ++k) {
    const double s = LargestSide(world.objects[k].mesh.Bounds());
    if (s < smallest) {
      smallest = s;
      check.object = static_cast<int>(k);
    }
  }
  if (smallest < kMinObjectFloatSteps * step) {
    check.breach = LimitBreach::kTooSmall;
    check.reason = "object '" + world.objects[check.object].name + "' spans " + FormatValue(smallest) +
                   " m, less than " + std::to_string(kMinObjectFloatSteps) + " float steps of " +
                   FormatValue(step) + " m in a world " + FormatValue(side) +
                   " m across (it would collapse in the lidar's single-precision scene)";
    return check;
  }
  check.object = -1;
  return check;
}

}  // namespace hoverguard
